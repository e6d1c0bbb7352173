# The envelope sweeps (slv-envelope): the simulator renders each case, the SDK's SensorExtractor
# extracts it, the simulator's truth scores it. docs/accuracy.md, host-tools/envelope/README-accuracy-section.md.
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# The converging mounting's calibration is compiled in, so the tool reads no file at run time.
set(SLV_CONVERGING_CALIBRATION_FILE ${PROJECT_SOURCE_DIR}/sdk/data/converging-calibration.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SLV_CONVERGING_CALIBRATION_FILE})
file(READ ${SLV_CONVERGING_CALIBRATION_FILE} SLV_CONVERGING_CALIBRATION_JSON)
configure_file(src/converging_calibration.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/converging_calibration.cpp @ONLY)

file(GLOB SLV_ENVELOPE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(slv_envelope STATIC ${SLV_ENVELOPE_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/converging_calibration.cpp)
target_include_directories(slv_envelope PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(slv_envelope PUBLIC slv_simulator slv_sdk slv_shared Threads::Threads PRIVATE slv_warnings)

add_executable(slv-envelope slv_envelope.cpp)
target_link_libraries(slv-envelope PRIVATE slv_envelope slv_tools_common CLI11::CLI11 slv_warnings)
