# Accuracy evaluation with PCL (plane, cylinder and ICP fits): host only, kept out of the SDK so
# that integrators do not need PCL.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PCL 1.13 REQUIRED COMPONENTS common kdtree search features sample_consensus segmentation registration filters)
add_library(slv_cloud_metrics STATIC cloud_metrics.cpp scene_measures.cpp)
target_include_directories(slv_cloud_metrics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(slv_cloud_metrics SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(slv_cloud_metrics PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(slv_cloud_metrics PUBLIC slv_simulator slv_sdk nlohmann_json::nlohmann_json PRIVATE ${PCL_LIBRARIES} slv_warnings)
add_executable(slv-evaluate slv_evaluate.cpp)
target_link_libraries(slv-evaluate PRIVATE slv_cloud_metrics slv_sdk slv_tools_common CLI11::CLI11 slv_warnings)
set_source_files_properties(cloud_metrics.cpp PROPERTIES COMPILE_OPTIONS "-Wno-array-bounds")  # in PCL/Eigen code inlined here
