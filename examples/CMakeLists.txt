# The SDK's examples: a project of its own, built against an installed SDK (docs/sdk.md, "Getting
# started"), as an integrator's project would be:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<where the SDK is installed>
#   cmake --build build-examples
cmake_minimum_required(VERSION 3.25)
project(slv_examples LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

# Finds slvConfig.cmake under CMAKE_PREFIX_PATH, and through it Eigen3 and nlohmann_json.
find_package(slv 0.1 REQUIRED)
message(STATUS "slv ${slv_VERSION} from ${slv_DIR}")

# A recording -> features of every frame -> a world point cloud (PLY or PCD).
add_executable(slv_example_recording_to_cloud recording_to_cloud.cpp)
target_link_libraries(slv_example_recording_to_cloud PRIVATE slv::sdk)

# A cloud file read back: how many points, where, from which lasers and surfaces.
add_executable(slv_example_read_cloud read_cloud.cpp)
target_link_libraries(slv_example_read_cloud PRIVATE slv::sdk)
