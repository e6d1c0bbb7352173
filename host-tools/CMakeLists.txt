# Host tools: command-line tools (later: viewer, recorder, flasher, simulator, evaluation).
add_subdirectory(extract)
