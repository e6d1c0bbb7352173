# The command-line tools run as a user runs them, with bad arguments and bad files: exit status
# and message checked (test_tool_runs.cpp), and the shared option checks and output writing
# (test_cli_checks.cpp).
file(GLOB SLV_CLI_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
set(slv_cli_tools slv-extract slv-cloud slv-evaluate slv-sim slv-nav-eval slv-envelope)
add_executable(slv_cli_tests ${SLV_CLI_TEST_SOURCES})
target_compile_definitions(slv_cli_tests PRIVATE
  SLV_EXTRACT_TOOL="$<TARGET_FILE:slv-extract>" SLV_CLOUD_TOOL="$<TARGET_FILE:slv-cloud>"
  SLV_EVALUATE_TOOL="$<TARGET_FILE:slv-evaluate>" SLV_SIM_TOOL="$<TARGET_FILE:slv-sim>"
  SLV_NAV_EVAL_TOOL="$<TARGET_FILE:slv-nav-eval>" SLV_ENVELOPE_TOOL="$<TARGET_FILE:slv-envelope>")
target_link_libraries(slv_cli_tests PRIVATE slv_tools_common slv_test_support slv_sdk slv_catch_main slv_warnings)
add_dependencies(slv_cli_tests ${slv_cli_tools})
add_test(NAME cli_tests COMMAND slv_cli_tests)
set_tests_properties(cli_tests PROPERTIES TIMEOUT 600)
