# slv-nav-eval: the pose estimators of sdk/navigation/pose on a recording, against its ground truth.
find_package(CLI11 REQUIRED)
add_executable(slv-nav-eval slv_nav_eval.cpp)
target_link_libraries(slv-nav-eval PRIVATE slv_sdk slv_tools_common CLI11::CLI11 slv_warnings)
