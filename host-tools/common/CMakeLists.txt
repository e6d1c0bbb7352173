# Pieces shared by the host tools (progress display).
add_library(slv_tools_common STATIC src/progress_bar.cpp)
target_include_directories(slv_tools_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(slv_tools_common PRIVATE slv_warnings)
