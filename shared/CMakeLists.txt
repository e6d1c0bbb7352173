# The code compiled both for the device and for the host: stripe extraction, pipe features,
# fixed-point helpers. Fixed point only, no heap, no exceptions, no RTTI.
file(GLOB_RECURSE SLV_SHARED_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(slv_shared STATIC ${SLV_SHARED_SOURCES})
target_include_directories(slv_shared PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(slv_shared PRIVATE slv_warnings slv_embedded_rules)
