# Google Benchmark of the stripe extraction on the reference frames: memory-read floor, the core,
# the OpenCV baseline and the core's stages. Built with the same flags as the core (the build type's).
find_package(benchmark REQUIRED)
add_executable(slv_bench_extraction bench_extraction.cpp bench_core_stages.cpp bench_frames.cpp)
target_compile_definitions(slv_bench_extraction PRIVATE SLV_REFERENCE_DIR="${SLV_REFERENCE_DIR}")
target_link_libraries(slv_bench_extraction PRIVATE slv_opencv_reference slv_sdk slv_shared benchmark::benchmark slv_warnings)
