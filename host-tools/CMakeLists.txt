# Host tools: command-line tools (later: viewer, recorder, flasher, simulator, evaluation).
add_subdirectory(common)
add_subdirectory(extract)
add_subdirectory(cloud)
add_subdirectory(evaluation)
add_subdirectory(simulator)
add_subdirectory(navigation)
add_subdirectory(envelope)
