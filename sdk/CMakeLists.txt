# The host SDK: optics through the flat port, calibration-derived settings (later: transports,
# triangulation, DVL fusion, point clouds, tracking control).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
file(GLOB_RECURSE SLV_SDK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# clock/ (the device-to-host clock mapping, docs/clock.md), features/ (eq. 5 in double precision)
# and device/ (the decoder of the device's packet stream, docs/protocol.md) are listed by name.
list(FILTER SLV_SDK_SOURCES EXCLUDE REGEX "/src/(clock|features|device)/")
add_library(slv_sdk STATIC ${SLV_SDK_SOURCES}
  ${CMAKE_CURRENT_SOURCE_DIR}/src/clock/device_clock_mapper.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/features/pipe_pose_exact.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/device/stream_decoder.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/device/command_writer.cpp)
target_include_directories(slv_sdk PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(slv_sdk PUBLIC slv_shared Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE slv_warnings)
# Recordings name the software that wrote them.
target_compile_definitions(slv_sdk PRIVATE SLV_VERSION="${PROJECT_VERSION}")
