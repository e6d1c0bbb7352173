# Tests. unit/: tests of shared/, built for the host and for the Cortex-M7 (run under QEMU).
# host/: host-only tests (OpenCV cross-checks, reference frames). support/: host test aids.
set(SLV_REFERENCE_DIR "${PROJECT_SOURCE_DIR}/../shared/reference" CACHE PATH
    "The reference material beside the checkout (frames with ground truth, protocol vectors)")
set(SLV_GOLDEN_DIR "${CMAKE_CURRENT_SOURCE_DIR}/golden")

file(GLOB SLV_UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)

if(NOT SLV_DEVICE_BUILD)
  find_package(Catch2 2.13 REQUIRED)
  add_library(slv_catch_main STATIC catch_main.cpp)
  target_link_libraries(slv_catch_main PUBLIC Catch2::Catch2)

  # The shared-core tests on the host: the same sources as on the target.
  add_executable(slv_shared_tests ${SLV_UNIT_TEST_SOURCES})
  target_compile_definitions(slv_shared_tests PRIVATE SLV_GOLDEN_DIR="${SLV_GOLDEN_DIR}")
  target_link_libraries(slv_shared_tests PRIVATE slv_shared slv_catch_main)
  add_test(NAME shared_tests_host COMMAND slv_shared_tests)

  # Host test aids (PGM, synthetic frames, reference frames) and the host-only tests.
  find_package(nlohmann_json 3 REQUIRED)
  file(GLOB SLV_TEST_SUPPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
  add_library(slv_test_support STATIC ${SLV_TEST_SUPPORT_SOURCES})
  target_include_directories(slv_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(slv_test_support PUBLIC slv_shared nlohmann_json::nlohmann_json PRIVATE slv_warnings)

  file(GLOB SLV_HOST_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/host/*.cpp)
  add_executable(slv_host_tests ${SLV_HOST_TEST_SOURCES})
  target_compile_definitions(slv_host_tests PRIVATE
    SLV_REFERENCE_DIR="${SLV_REFERENCE_DIR}" SLV_GOLDEN_DIR="${SLV_GOLDEN_DIR}")
  target_link_libraries(slv_host_tests PRIVATE slv_test_support slv_shared slv_catch_main slv_warnings)
  add_test(NAME host_tests COMMAND slv_host_tests)
endif()
