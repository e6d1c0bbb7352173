# The transports (serial over a pseudo-terminal pair, TCP against a loopback server) and the one
# source interface (open(uri), paced replay, live reconnects): slv_source_tests on the host; the
# firmware in QEMU as a live source over tcp:// (qemu_tcp_source.sh) in the m7 build.
if(NOT SLV_DEVICE_BUILD)
  add_executable(slv_source_tests
    test_recording_source.cpp
    test_serial_source.cpp
    test_source_uri.cpp
    test_tcp_source.cpp)
  target_link_libraries(slv_source_tests PRIVATE slv_test_support slv_sdk slv_shared slv_catch_main slv_warnings)
  add_test(NAME source_tests COMMAND slv_source_tests)
  set_tests_properties(source_tests PROPERTIES LABELS source TIMEOUT 120)

  # The host side of source_qemu_tcp_m7.
  add_executable(slv_qemu_tcp_source qemu_tcp_source.cpp)
  target_link_libraries(slv_qemu_tcp_source PRIVATE slv_sdk slv_shared slv_warnings)
else()
  # Needs the host-release build's slv-sim, slv_e2e_device_stream and slv_qemu_tcp_source
  # (SLV_HOST_BUILD_DIR, firmware/qemu_image); skipped (77) without them.
  add_test(NAME source_qemu_tcp_m7 COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/qemu_tcp_source.sh)
  set_tests_properties(source_qemu_tcp_m7 PROPERTIES LABELS "m7;firmware;source" TIMEOUT 600 SKIP_RETURN_CODE 77
                       ENVIRONMENT "SLV_RUN_M7=${SLV_QEMU_RUN_M7};SLV_FIRMWARE_ELF=$<TARGET_FILE:slv_firmware_qemu>;SLV_HOST_BUILD_DIR=${SLV_HOST_BUILD_DIR}")
endif()
