# Board support for QEMU's mps2-an500 (Cortex-M7): vector table, reset, fault reporting, and the
# two link flavours as interface libraries that programs link to.
add_library(slv_board_common OBJECT vectors.c reset.c faults.c semihosting.c)
target_compile_options(slv_board_common PRIVATE -Wall -Wextra)

# Semihosted: newlib's rdimon (printf, fopen of host files, argv, exit status), full newlib with
# working C++ exceptions and a heap. For on-target tests and benchmarks.
add_library(slv_board_semihosted INTERFACE)
target_sources(slv_board_semihosted INTERFACE $<TARGET_OBJECTS:slv_board_common>)
target_link_options(slv_board_semihosted INTERFACE
  --specs=rdimon.specs -L${CMAKE_CURRENT_SOURCE_DIR} -T semihosted.ld -Wl,--gc-sections
  -Wl,-Map=$<TARGET_PROPERTY:BINARY_DIR>/$<TARGET_PROPERTY:NAME>.map)
set_property(TARGET slv_board_semihosted PROPERTY INTERFACE_LINK_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/semihosted.ld ${CMAKE_CURRENT_SOURCE_DIR}/sections.ld ${CMAKE_CURRENT_SOURCE_DIR}/memory.ld)

# Firmware image: newlib-nano without its crt0 (image_start.c), own stack, no heap, no
# exceptions, no RTTI, unused sections dropped.
add_library(slv_board_image_start OBJECT image_start.c)
target_compile_options(slv_board_image_start PRIVATE -Wall -Wextra --specs=nano.specs)
add_library(slv_board_image INTERFACE)
target_sources(slv_board_image INTERFACE $<TARGET_OBJECTS:slv_board_common> $<TARGET_OBJECTS:slv_board_image_start>)
target_compile_options(slv_board_image INTERFACE --specs=nano.specs
  $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti -fno-threadsafe-statics>)
target_link_options(slv_board_image INTERFACE
  --specs=nano.specs --specs=nosys.specs -nostartfiles -L${CMAKE_CURRENT_SOURCE_DIR} -T image.ld -Wl,--gc-sections
  -Wl,-Map=$<TARGET_PROPERTY:BINARY_DIR>/$<TARGET_PROPERTY:NAME>.map)
set_property(TARGET slv_board_image PROPERTY INTERFACE_LINK_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/image.ld ${CMAKE_CURRENT_SOURCE_DIR}/sections.ld ${CMAKE_CURRENT_SOURCE_DIR}/memory.ld)

# The port of the board interface (board/board.hpp) for the firmware image: UART0 link, timer 0
# time base, CMSDK watchdog, frames and tables from host files through semihosting. An object
# library, so that the interrupt handlers it defines always replace the vector table's weak ones.
add_library(slv_board_mps2_port OBJECT
  uart_link.cpp timer_clock.cpp cmsdk_watchdog.cpp host_files.cpp host_camera.cpp host_table_storage.cpp cxx_runtime.cpp)
target_compile_options(slv_board_mps2_port PRIVATE --specs=nano.specs -mgeneral-regs-only)
target_link_libraries(slv_board_mps2_port PRIVATE slv_shared slv_warnings slv_embedded_rules)
