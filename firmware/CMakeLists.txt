# Device-only code (Cortex-M7): board support, firmware images, and the checks that hold the
# firmware to its rules (no heap, no exceptions, no floating point in shared/, size budgets).
include(SlvQemu)

# The shared core is fixed point: on the device it may not touch the FPU at all. Without this GCC
# still moves 64-bit integer data through FPU registers (vldr/vstr d7 for an 8-byte constant);
# with it, any float in shared/ is a compile error. check-no-float (checks/) verifies the result.
target_compile_options(slv_shared PRIVATE -mgeneral-regs-only)

add_subdirectory(board/mps2_an500)
add_subdirectory(core)
add_subdirectory(core_image)
add_subdirectory(qemu_image)
add_subdirectory(checks)

# size-report.txt in the build directory, on every build; fails the build over budget.
add_custom_target(size-report ALL
  COMMAND ${CMAKE_COMMAND} -DSIZE=${SLV_ARM_SIZE} -DLIB=$<TARGET_FILE:slv_shared>
          -DELF=$<TARGET_FILE:slv_core_image> -DOUT=${CMAKE_BINARY_DIR}/size-report.txt
          -DFLASH_BUDGET=262144 -DRAM_BUDGET=524288 -P ${PROJECT_SOURCE_DIR}/cmake/SizeReport.cmake
  COMMENT "Size report and firmware budgets"
  VERBATIM)
add_dependencies(size-report slv_shared slv_core_image)

# The frame-loop firmware image under the same budgets.
add_custom_target(size-report-firmware-qemu ALL
  COMMAND ${CMAKE_COMMAND} -DSIZE=${SLV_ARM_SIZE} -DLIB=$<TARGET_FILE:slv_firmware_core>
          -DELF=$<TARGET_FILE:slv_firmware_qemu> -DOUT=${CMAKE_BINARY_DIR}/size-report-firmware-qemu.txt
          -DFLASH_BUDGET=262144 -DRAM_BUDGET=524288 -P ${PROJECT_SOURCE_DIR}/cmake/SizeReport.cmake
  COMMENT "Size report and firmware budgets: slv_firmware_qemu"
  VERBATIM)
add_dependencies(size-report-firmware-qemu slv_firmware_core slv_firmware_qemu)

# The line-streaming image: the same budgets, and no external RAM at all (no frame buffer).
add_custom_target(size-report-firmware-qemu-line ALL
  COMMAND ${CMAKE_COMMAND} -DSIZE=${SLV_ARM_SIZE} -DLIB=$<TARGET_FILE:slv_firmware_core>
          -DELF=$<TARGET_FILE:slv_firmware_qemu_line> -DOUT=${CMAKE_BINARY_DIR}/size-report-firmware-qemu-line.txt
          -DFLASH_BUDGET=262144 -DRAM_BUDGET=524288 -DEXTERNAL_BUDGET=0 -P ${PROJECT_SOURCE_DIR}/cmake/SizeReport.cmake
  COMMENT "Size report and firmware budgets: slv_firmware_qemu_line"
  VERBATIM)
add_dependencies(size-report-firmware-qemu-line slv_firmware_core slv_firmware_qemu_line)
