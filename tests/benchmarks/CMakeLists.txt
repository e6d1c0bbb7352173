# Google Benchmark of the stripe extraction on the reference frames: memory-read floor, the core,
# the OpenCV baseline and the core's stages. Built with the same flags as the core (the build type's).
find_package(benchmark REQUIRED)
add_executable(slv_bench_extraction bench_extraction.cpp bench_core_stages.cpp bench_frames.cpp)
target_compile_definitions(slv_bench_extraction PRIVATE SLV_REFERENCE_DIR="${SLV_REFERENCE_DIR}")
target_link_libraries(slv_bench_extraction PRIVATE slv_opencv_reference slv_sdk slv_shared benchmark::benchmark slv_warnings)

# Triangulation: planar baseline, exact solved per point, table lookup; profiles and raw frames to
# world points.
add_executable(slv_bench_triangulation bench_triangulation.cpp)
target_compile_definitions(slv_bench_triangulation PRIVATE SLV_REFERENCE_DIR="${SLV_REFERENCE_DIR}")
target_link_libraries(slv_bench_triangulation PRIVATE slv_test_support slv_sdk slv_shared benchmark::benchmark slv_warnings)

# Reading a recording (the reader's CRC-32 work), intact and damaged.
add_executable(slv_bench_recording bench_recording.cpp)
target_link_libraries(slv_bench_recording PRIVATE slv_sdk slv_shared benchmark::benchmark slv_warnings)
