# The portable firmware core: the frame loop, its settings and telemetry, over the board
# interface (board/board.hpp). No board specifics, no heap, no exceptions, no floating point.
add_library(slv_firmware_core STATIC
  ../board/board.cpp telemetry.cpp loop_settings.cpp frame_loop.cpp result_text_sink.cpp
  packet_sink.cpp command_link.cpp frame_extraction.cpp)
target_compile_options(slv_firmware_core PRIVATE --specs=nano.specs -mgeneral-regs-only)
target_link_libraries(slv_firmware_core PUBLIC slv_shared PRIVATE slv_warnings slv_embedded_rules)
