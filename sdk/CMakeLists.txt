# The host SDK (README's sdk/ row): calibration, recordings, extraction set up from a calibration,
# triangulation, navigation (DVL, poses), reconstruction, point clouds, the device clock, the
# decoder of the device's stream, eq. 5 in double precision, the serial and TCP transports and the
# one source interface (live and replay). Installed as slv::sdk (cmake/SlvPackage.cmake); its
# sources are listed by name.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
# The USB transport (docs/usb.md): libusb for the bulk stream, hidapi's libusb backend for control.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SLV_LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)
pkg_check_modules(SLV_HIDAPI REQUIRED IMPORTED_TARGET hidapi-libusb)
add_library(slv_sdk STATIC
  src/calibration/calibration_file.cpp
  src/calibration/extraction_settings.cpp
  src/calibration/sensor_json.cpp
  src/clock/device_clock_mapper.cpp
  src/device/command_writer.cpp
  src/device/stream_decoder.cpp
  src/evaluation/pose_drift.cpp
  src/evaluation/stripe_score.cpp
  src/extraction/sensor_extractor.cpp
  src/features/pipe_pose_exact.cpp
  src/io/json_input.cpp
  src/io/pgm.cpp
  src/io/stream_error.cpp
  src/navigation/dvl/crc8.cpp
  src/navigation/dvl/host_clock.cpp
  src/navigation/dvl/json_protocol.cpp
  src/navigation/dvl/line_assembler.cpp
  src/navigation/dvl/messages.cpp
  src/navigation/dvl/posix_socket.cpp
  src/navigation/dvl/serial_protocol.cpp
  src/navigation/dvl/tcp_client.cpp
  src/navigation/pose/dead_reckoning_track.cpp
  src/navigation/pose/fused_estimator.cpp
  src/navigation/pose/navigation_input.cpp
  src/navigation/pose/pose_estimation.cpp
  src/navigation/pose/pose_source.cpp
  src/navigation/pose/pose_track.cpp
  src/optics/refraction.cpp
  src/pointcloud/cloud_format.cpp
  src/pointcloud/cloud_point.cpp
  src/pointcloud/cloud_reader.cpp
  src/pointcloud/cloud_writer.cpp
  src/reconstruction/recording_cloud.cpp
  src/reconstruction/world_points.cpp
  src/recording/record_format.cpp
  src/recording/recording_reader.cpp
  src/recording/recording_writer.cpp
  src/recording/records.cpp
  src/source/live_source.cpp
  src/source/open.cpp
  src/source/recording_source.cpp
  src/source/source.cpp
  src/source/source_uri.cpp
  src/triangulation/compact_table_builder.cpp
  src/triangulation/exact_sheet_model.cpp
  src/triangulation/laser_sheet.cpp
  src/triangulation/planar_sheet_model.cpp
  src/triangulation/sensor_triangulator.cpp
  src/triangulation/sheet_lookup_table.cpp
  src/transport/byte_link.cpp
  src/transport/serial_link.cpp
  src/transport/tcp_link.cpp
  src/transport/usb_byte_queue.cpp
  src/transport/usb_hid_reports.cpp
  src/transport/usb_link.cpp
  src/transport/usb_sensor.cpp
  src/transport/usb_stream_tracker.cpp)
add_library(slv::sdk ALIAS slv_sdk)
set_target_properties(slv_sdk PROPERTIES EXPORT_NAME sdk)
target_include_directories(slv_sdk PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# Public: the installed headers include Eigen's and nlohmann's. Threads: the DVL TCP client's link
# thread (nothing to link with glibc 2.34 and later, a static library's link dependency before).
# libusb and hidapi: private (no public header includes theirs), but link dependencies of the
# static library, so the installed config finds them again (slvConfig.cmake.in).
# slv_warnings is build-only.
target_link_libraries(slv_sdk PUBLIC slv_shared Eigen3::Eigen nlohmann_json::nlohmann_json
                              PRIVATE Threads::Threads PkgConfig::SLV_LIBUSB PkgConfig::SLV_HIDAPI $<BUILD_INTERFACE:slv_warnings>)
# Recordings name the software that wrote them.
target_compile_definitions(slv_sdk PRIVATE SLV_VERSION="${PROJECT_VERSION}")
