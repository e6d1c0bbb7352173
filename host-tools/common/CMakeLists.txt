# Pieces shared by the host tools (progress display, option checks, checked output files).
find_package(CLI11 REQUIRED)
add_library(slv_tools_common STATIC src/progress_bar.cpp src/cli_checks.cpp src/output_file.cpp)
target_include_directories(slv_tools_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(slv_tools_common PUBLIC CLI11::CLI11 PRIVATE slv_warnings)
