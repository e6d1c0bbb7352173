# The OpenCV / double-precision restatement of the stripe extraction: cross-check reference for
# the tests and baseline for the benchmark. Host only.
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
add_library(slv_opencv_reference STATIC opencv_pipeline.cpp pgm_mat.cpp)
target_include_directories(slv_opencv_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(slv_opencv_reference PUBLIC slv_shared opencv_core opencv_imgproc PRIVATE slv_warnings)
