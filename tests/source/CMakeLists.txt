# The transports (serial over a pseudo-terminal pair, TCP against a loopback server) and the one
# source interface (open(uri), paced replay, live reconnects): slv_source_tests.
add_executable(slv_source_tests
  test_recording_source.cpp
  test_serial_source.cpp
  test_source_uri.cpp
  test_tcp_source.cpp)
target_link_libraries(slv_source_tests PRIVATE slv_test_support slv_sdk slv_shared slv_catch_main slv_warnings)
add_test(NAME source_tests COMMAND slv_source_tests)
set_tests_properties(source_tests PROPERTIES LABELS source TIMEOUT 120)
