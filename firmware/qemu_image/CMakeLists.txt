# One firmware image for QEMU's mps2-an500 from main.cpp (no heap, no exceptions), checked after
# every link that nothing of the heap or of exceptions is linked in.
function(slv_add_qemu_image name)
  add_executable(${name} main.cpp)
  target_link_libraries(${name} PRIVATE slv_board_mps2_port slv_firmware_core slv_shared slv_board_image
                                        slv_warnings slv_embedded_rules)
  target_compile_definitions(${name} PRIVATE ${ARGN})
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND ${CMAKE_COMMAND} -DNM=${SLV_ARM_NM} -DELF=$<TARGET_FILE:${name}>
            -P ${PROJECT_SOURCE_DIR}/cmake/CheckNoHeapNoThrow.cmake
    VERBATIM)
endfunction()

# slv_firmware_qemu: the frame loop on whole frames.
slv_add_qemu_image(slv_firmware_qemu)
# slv_firmware_qemu_line: the same firmware in line streaming (firmware/core/frame_extraction.hpp,
# LineExtraction): rows from the camera as they come, no frame buffer at all, and none of the
# whole-frame extraction's memory.
slv_add_qemu_image(slv_firmware_qemu_line SLV_LINE_STREAMING=1)

if(NOT SLV_BUILD_TESTS)
  return()
endif()

add_test(NAME check_no_heap_no_throw_firmware_qemu
         COMMAND ${CMAKE_COMMAND} -DNM=${SLV_ARM_NM} -DELF=$<TARGET_FILE:slv_firmware_qemu>
                 -P ${PROJECT_SOURCE_DIR}/cmake/CheckNoHeapNoThrow.cmake)
set_tests_properties(check_no_heap_no_throw_firmware_qemu PROPERTIES LABELS build-check)
add_test(NAME check_no_heap_no_throw_firmware_qemu_line
         COMMAND ${CMAKE_COMMAND} -DNM=${SLV_ARM_NM} -DELF=$<TARGET_FILE:slv_firmware_qemu_line>
                 -P ${PROJECT_SOURCE_DIR}/cmake/CheckNoHeapNoThrow.cmake)
set_tests_properties(check_no_heap_no_throw_firmware_qemu_line PROPERTIES LABELS build-check)

# The image's tests under QEMU (tests/*.sh; each names what it checks). -icount shift=1: the
# guest's clock advances 2 ns per instruction, so that times and overruns are deterministic.
set(fw_test ${CMAKE_CURRENT_SOURCE_DIR}/tests)
set(fw_env SLV_RUN_M7=${SLV_QEMU_RUN_M7} SLV_FIRMWARE_ELF=$<TARGET_FILE:slv_firmware_qemu> SLV_GOLDEN_DIR=${PROJECT_SOURCE_DIR}/tests/golden
           SLV_EXPECT_RESULT=${SLV_EXPECT_RESULT})
function(slv_add_firmware_test name script)
  add_test(NAME ${name} COMMAND bash ${fw_test}/${script} ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS "m7;firmware" TIMEOUT 600 ENVIRONMENT "${fw_env}")
endfunction()
slv_add_firmware_test(firmware_uart_tx_m7 uart_tx.sh)
slv_add_firmware_test(firmware_time_base_m7 time_base.sh)
slv_add_firmware_test(firmware_golden_frames_m7 golden_frames.sh)
slv_add_firmware_test(firmware_uart_rx_m7 uart_rx.sh)
slv_add_firmware_test(firmware_overrun_m7 overrun.sh)
slv_add_firmware_test(firmware_watchdog_m7 watchdog.sh)
slv_add_firmware_test(firmware_camera_storage_m7 camera_storage.sh)
slv_add_firmware_test(firmware_stream_m7 stream.sh)
slv_add_firmware_test(firmware_commands_m7 commands.sh)
slv_add_firmware_test(firmware_commands_streaming_m7 commands_streaming.sh)
slv_add_firmware_test(firmware_line_streaming_m7 line_streaming.sh)
set_property(TEST firmware_line_streaming_m7 APPEND PROPERTY ENVIRONMENT SLV_FIRMWARE_LINE_ELF=$<TARGET_FILE:slv_firmware_qemu_line>)

# End to end: needs the host-release build's slv-sim and slv_e2e_device_stream (test-all.sh builds
# every preset before it tests any); skipped (77) when they are not there.
set(SLV_HOST_BUILD_DIR "${PROJECT_SOURCE_DIR}/build/host-release" CACHE PATH
    "The host build whose tools the end-to-end firmware test runs (slv-sim, slv_e2e_device_stream)")
add_test(NAME firmware_e2e_survey_m7 COMMAND bash ${fw_test}/e2e_survey.sh)
set_tests_properties(firmware_e2e_survey_m7 PROPERTIES LABELS "m7;firmware" TIMEOUT 600 SKIP_RETURN_CODE 77
                     ENVIRONMENT "${fw_env};SLV_HOST_BUILD_DIR=${SLV_HOST_BUILD_DIR};SLV_FIRMWARE_LINE_ELF=$<TARGET_FILE:slv_firmware_qemu_line>")
