find_package(CLI11 REQUIRED)
set(SLV_REFERENCE_DIR "${PROJECT_SOURCE_DIR}/../shared/reference" CACHE PATH
    "The reference material beside the checkout (frames with ground truth, protocol vectors)")
add_executable(slv-extract slv_extract.cpp)
target_compile_definitions(slv-extract PRIVATE SLV_DEFAULT_REFERENCE_DIR="${SLV_REFERENCE_DIR}")
target_link_libraries(slv-extract PRIVATE slv_sdk slv_shared slv_tools_common CLI11::CLI11 slv_warnings)
