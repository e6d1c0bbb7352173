# Host tools (CLI, viewer, recorder, flasher, simulator, evaluation).
