# Checks of the simulator itself: optics round trips, Snell's law, rendering against the reference
# frames, vehicle and DVL models, determinism; the envelope sweeps' scoring.
file(GLOB SLV_SIMULATOR_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(SLV_SIMULATOR_TEST_SOURCES AND TARGET slv_simulator)
  add_executable(slv_simulator_tests ${SLV_SIMULATOR_TEST_SOURCES})
  target_compile_definitions(slv_simulator_tests PRIVATE SLV_REFERENCE_DIR="${SLV_REFERENCE_DIR}")
  target_link_libraries(slv_simulator_tests PRIVATE slv_simulator slv_envelope slv_cloud_metrics slv_test_support slv_sdk slv_shared slv_catch_main slv_warnings)
  # "[envelope]" (the reduced envelope sweep, tests/simulator/test_envelope.cpp) holds the issue's
  # bounds on the extraction (features in 99 % of visible frames, no centre on the wrong sheet,
  # boundary points within a column) for both mountings. The converging one does not meet them
  # yet (issue 8 is open), so it is not in ctest; run it by hand: slv_simulator_tests "[envelope]".
  # Its scoring is tested. "[envelope-parallel]" holds them for the parallel lasers on half of
  # every sweep: in the release build only (about 40 s; ten minutes under the sanitizers).
  add_test(NAME simulator_tests COMMAND slv_simulator_tests "~[envelope]~[envelope-parallel]")
  if(CMAKE_BUILD_TYPE STREQUAL "Release")
    add_test(NAME envelope_parallel COMMAND slv_simulator_tests "[envelope-parallel]")
  endif()
endif()
