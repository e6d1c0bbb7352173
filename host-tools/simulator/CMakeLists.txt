# The simulator: an independent forward model of the sensor, the water, the scene, the vehicle
# and the DVL (scene -> pixels). It never calls the SDK's triangulation (the inverse model).
# Each sub-folder holds one part; all of them form the library slv_simulator.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
file(GLOB_RECURSE SLV_SIMULATOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp)
list(FILTER SLV_SIMULATOR_SOURCES EXCLUDE REGEX "/tools/")
if(SLV_SIMULATOR_SOURCES)
  add_library(slv_simulator STATIC ${SLV_SIMULATOR_SOURCES})
  target_include_directories(slv_simulator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(slv_simulator PUBLIC slv_sdk Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE slv_warnings)
endif()

# Google Benchmark of the renderer (scene -> pixels) on the reference cases: slv_bench_render.
if(SLV_BUILD_BENCHMARKS AND TARGET slv_simulator)
  find_package(benchmark REQUIRED)
  if(NOT SLV_REFERENCE_DIR)
    set(SLV_REFERENCE_DIR "${PROJECT_SOURCE_DIR}/../shared/reference")
  endif()
  add_executable(slv_bench_render tools/bench_render.cpp)
  target_compile_definitions(slv_bench_render PRIVATE SLV_REFERENCE_DIR="${SLV_REFERENCE_DIR}")
  target_link_libraries(slv_bench_render PRIVATE slv_simulator slv_test_support benchmark::benchmark slv_warnings)
endif()

# slv-sim: a preset rendered as a whole survey into a recording.
if(TARGET slv_simulator)
  find_package(CLI11 REQUIRED)
  add_executable(slv-sim tools/slv_sim.cpp)
  target_link_libraries(slv-sim PRIVATE slv_simulator slv_tools_common CLI11::CLI11 slv_warnings)
endif()
