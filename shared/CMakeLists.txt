# The code compiled both for the device and for the host: stripe extraction, pipe features,
# fixed-point helpers. Fixed point only, no heap, no exceptions, no RTTI.
file(GLOB_RECURSE SLV_SHARED_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(slv_shared STATIC ${SLV_SHARED_SOURCES})
add_library(slv::shared ALIAS slv_shared)
# Installed as slv::shared (cmake/SlvPackage.cmake); the installed copy's include path is set there.
set_target_properties(slv_shared PROPERTIES EXPORT_NAME shared)
target_include_directories(slv_shared PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# Build-only: a static library's private links are exported, and these are compile flags alone.
target_link_libraries(slv_shared PRIVATE $<BUILD_INTERFACE:slv_warnings> $<BUILD_INTERFACE:slv_embedded_rules>)
# CRC-32 a byte at a time through a compile-time table on every build (checksum/crc32.hpp): the
# host reads recordings of hundreds of MB, the device frames every packet it sends (bit by bit,
# the feature and profile packets cost the M7 about 60 instructions a byte).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/checksum/crc32.cpp PROPERTIES COMPILE_DEFINITIONS SLV_CRC32_TABLE=1)
