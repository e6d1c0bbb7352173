# Tests. unit/: tests of shared/, built for the host and for the Cortex-M7 (run under QEMU).
# host/: host-only tests (OpenCV cross-checks, reference frames). support/: host test aids.
set(SLV_REFERENCE_DIR "${PROJECT_SOURCE_DIR}/../shared/reference" CACHE PATH
    "The reference material beside the checkout (frames with ground truth, protocol vectors)")
set(SLV_GOLDEN_DIR "${CMAKE_CURRENT_SOURCE_DIR}/golden")

file(GLOB SLV_UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)

# The portable firmware core (firmware/core/) with its test on a fake board (firmware/), built
# from source for the host and for the M7 (semihosted), like the shared core's tests.
set(SLV_FIRMWARE_CORE_TEST_SOURCES
  ${PROJECT_SOURCE_DIR}/firmware/board/board.cpp ${PROJECT_SOURCE_DIR}/firmware/core/telemetry.cpp
  ${PROJECT_SOURCE_DIR}/firmware/core/loop_settings.cpp ${PROJECT_SOURCE_DIR}/firmware/core/frame_loop.cpp
  ${PROJECT_SOURCE_DIR}/firmware/core/packet_sink.cpp ${PROJECT_SOURCE_DIR}/firmware/core/command_link.cpp
  ${PROJECT_SOURCE_DIR}/firmware/core/frame_extraction.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/firmware/test_frame_loop.cpp ${CMAKE_CURRENT_SOURCE_DIR}/firmware/test_packet_link.cpp)

if(NOT SLV_DEVICE_BUILD)
  find_package(Catch2 2.13 REQUIRED)
  add_library(slv_catch_main STATIC catch_main.cpp)
  target_link_libraries(slv_catch_main PUBLIC Catch2::Catch2)

  # The shared-core tests on the host: the same sources as on the target.
  add_executable(slv_shared_tests ${SLV_UNIT_TEST_SOURCES})
  target_compile_definitions(slv_shared_tests PRIVATE
    SLV_GOLDEN_DIR="${SLV_GOLDEN_DIR}" SLV_REFERENCE_DIR="${SLV_REFERENCE_DIR}")
  target_link_libraries(slv_shared_tests PRIVATE slv_shared slv_catch_main)
  add_test(NAME shared_tests_host COMMAND slv_shared_tests)

  add_executable(slv_firmware_core_tests ${SLV_FIRMWARE_CORE_TEST_SOURCES})
  target_compile_definitions(slv_firmware_core_tests PRIVATE SLV_GOLDEN_DIR="${SLV_GOLDEN_DIR}")
  target_link_libraries(slv_firmware_core_tests PRIVATE slv_shared slv_catch_main)
  add_test(NAME firmware_core_tests_host COMMAND slv_firmware_core_tests)

  # Host test aids (PGM, synthetic frames, reference frames) and the host-only tests.
  find_package(nlohmann_json 3 REQUIRED)
  file(GLOB SLV_TEST_SUPPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
  add_library(slv_test_support STATIC ${SLV_TEST_SUPPORT_SOURCES})
  target_include_directories(slv_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(slv_test_support PUBLIC slv_sdk slv_shared nlohmann_json::nlohmann_json PRIVATE slv_warnings)

  file(GLOB SLV_HOST_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/host/*.cpp)
  add_executable(slv_host_tests ${SLV_HOST_TEST_SOURCES})
  target_compile_definitions(slv_host_tests PRIVATE
    SLV_REFERENCE_DIR="${SLV_REFERENCE_DIR}" SLV_GOLDEN_DIR="${SLV_GOLDEN_DIR}"
    SLV_SDK_DATA_DIR="${PROJECT_SOURCE_DIR}/sdk/data")
  target_link_libraries(slv_host_tests PRIVATE slv_test_support slv_sdk slv_shared slv_catch_main slv_warnings)
  # The DVL tests (host/test_dvl_*.cpp) read the simulator's DVL lines and use its command responder.
  target_link_libraries(slv_host_tests PRIVATE slv_simulator)
  add_test(NAME host_tests COMMAND slv_host_tests)
  # PCL reads the SDK's point-cloud files back (test_pointcloud_pcl.cpp); the SDK does not use PCL.
  find_package(PCL 1.13 REQUIRED COMPONENTS common io)
  target_include_directories(slv_host_tests SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_link_libraries(slv_host_tests PRIVATE ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES})

  # The transports and the one source interface (tests/source/).
  add_subdirectory(source)

  # The simulator's own checks (tests/simulator/).
  add_subdirectory(simulator)

  # The command-line tools run with bad options and files (tests/cli/).
  add_subdirectory(cli)

  # The USB transport against an emulated sensor under umockdev (tests/usb/).
  add_subdirectory(usb)

  # The SDK installed and used by examples/ through find_package(slv) (tests/package/).
  add_subdirectory(package)

  # Writes tests/golden/ (run by hand when the extraction's output is meant to change).
  add_executable(slv_make_golden_vectors tools/make_golden_vectors.cpp)
  target_link_libraries(slv_make_golden_vectors PRIVATE slv_test_support slv_sdk slv_shared)
  # Writes tests/golden/protocol/ (the protocol's version 1 golden packets; docs/protocol.md).
  add_executable(slv_make_golden_packets tools/make_golden_packets.cpp)
  target_link_libraries(slv_make_golden_packets PRIVATE slv_shared slv_warnings)
  # The host side of the firmware's end-to-end test (firmware/qemu_image/tests/e2e_survey.sh).
  # With the firmware core's frame extraction (line streaming's host build for `check --line`).
  add_executable(slv_e2e_device_stream tools/e2e_device_stream.cpp ${PROJECT_SOURCE_DIR}/firmware/core/frame_extraction.cpp
                                       ${PROJECT_SOURCE_DIR}/firmware/board/board.cpp)
  target_link_libraries(slv_e2e_device_stream PRIVATE slv_sdk slv_shared slv_warnings)

  # The readers' fuzz targets, here replaying their seed corpora (the fuzz preset runs libFuzzer).
  if(NOT SLV_BUILD_FUZZERS)
    add_subdirectory(fuzz)
  endif()

  # OpenCV restatement of the stripe extraction: cross-check reference and benchmark baseline.
  add_subdirectory(opencv)
  target_link_libraries(slv_host_tests PRIVATE slv_opencv_reference)
  if(SLV_BUILD_BENCHMARKS)
    add_subdirectory(benchmarks)
  endif()
endif()

if(SLV_DEVICE_BUILD)
  # The shared-core tests on the Cortex-M7, run under QEMU (semihosted: golden files are opened
  # on the host through semihosting, so the same absolute SLV_GOLDEN_DIR works).
  include(SlvQemu)

  # Catch2 is the host's header; the target sees it through a directory that holds only a
  # `catch2` link, so that no other host header can leak into a device build.
  find_path(SLV_CATCH2_INCLUDE_DIR catch2/catch.hpp PATHS /usr/include NO_DEFAULT_PATH NO_CMAKE_FIND_ROOT_PATH)
  if(NOT SLV_CATCH2_INCLUDE_DIR)
    message(FATAL_ERROR "catch2/catch.hpp not found (Debian package catch2)")
  endif()
  set(catch2_link_dir ${CMAKE_CURRENT_BINARY_DIR}/catch2-include)
  file(MAKE_DIRECTORY ${catch2_link_dir})
  file(CREATE_LINK ${SLV_CATCH2_INCLUDE_DIR}/catch2 ${catch2_link_dir}/catch2 SYMBOLIC)
  add_library(slv_catch2_m7 INTERFACE)
  target_include_directories(slv_catch2_m7 SYSTEM INTERFACE ${catch2_link_dir})
  target_compile_definitions(slv_catch2_m7 INTERFACE CATCH_CONFIG_NO_POSIX_SIGNALS)

  # Catch2's main in its own library: its object takes about 15 s to compile, once.
  add_library(slv_catch_main_m7 STATIC catch_main.cpp)
  target_link_libraries(slv_catch_main_m7 PUBLIC slv_catch2_m7)

  add_executable(slv_shared_tests_m7 ${SLV_UNIT_TEST_SOURCES})
  target_compile_definitions(slv_shared_tests_m7 PRIVATE
    SLV_GOLDEN_DIR="${SLV_GOLDEN_DIR}" SLV_REFERENCE_DIR="${SLV_REFERENCE_DIR}")
  target_link_libraries(slv_shared_tests_m7 PRIVATE slv_shared slv_catch_main_m7 slv_board_semihosted)
  slv_add_m7_test(shared_tests_m7 slv_shared_tests_m7)

  add_executable(slv_firmware_core_tests_m7 ${SLV_FIRMWARE_CORE_TEST_SOURCES})
  target_compile_definitions(slv_firmware_core_tests_m7 PRIVATE SLV_GOLDEN_DIR="${SLV_GOLDEN_DIR}")
  target_link_libraries(slv_firmware_core_tests_m7 PRIVATE slv_shared slv_catch_main_m7 slv_board_semihosted)
  slv_add_m7_test(firmware_core_tests_m7 slv_firmware_core_tests_m7)

  # The firmware in QEMU as the SDK's live source over tcp:// (tests/source/).
  add_subdirectory(source)

  # Instructions per frame on the target (scripts/m7-instructions-per-frame.sh; a benchmark, not a test).
  add_executable(slv_extract_instructions_m7 benchmarks/m7/extract_instructions.cpp)
  target_compile_definitions(slv_extract_instructions_m7 PRIVATE SLV_REFERENCE_DIR="${SLV_REFERENCE_DIR}")
  target_link_libraries(slv_extract_instructions_m7 PRIVATE slv_shared slv_board_semihosted)
  set_target_properties(slv_extract_instructions_m7 PROPERTIES SUFFIX .elf)

  # Instruction counting (scripts/count-instructions.sh) works on the smoke tests; skipped (77)
  # while the QEMU plugin is not built (scripts/build-qemu-insn-plugin.sh).
  add_test(NAME insn_count_smoke_m7
           COMMAND bash ${SLV_EXPECT_RESULT} -s 0 -m "^instructions: [1-9][0-9]*$"
                   -- bash ${PROJECT_SOURCE_DIR}/scripts/count-instructions.sh $<TARGET_FILE:slv_shared_tests_m7> [smoke])
  set_tests_properties(insn_count_smoke_m7 PROPERTIES LABELS m7 SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
