# The USB transport against an emulated sensor on umockdev's fake bus (docs/usb.md, "Testing"):
# the test runs under umockdev-wrapper, which preloads the fake sysfs and device nodes.
pkg_check_modules(SLV_UMOCKDEV REQUIRED IMPORTED_TARGET umockdev-1.0 glib-2.0 gobject-2.0)
find_program(SLV_UMOCKDEV_WRAPPER umockdev-wrapper REQUIRED)

add_executable(slv_usb_tests test_usb_byte_queue.cpp test_usb_sensor.cpp test_usb_source.cpp test_usb_stream_tracker.cpp usb_emulator.cpp)
target_compile_definitions(slv_usb_tests PRIVATE SLV_GOLDEN_DIR="${SLV_GOLDEN_DIR}")
target_link_libraries(slv_usb_tests PRIVATE slv_sdk slv_shared slv_catch_main PkgConfig::SLV_UMOCKDEV)
add_test(NAME usb_tests COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run-under-umockdev.sh $<TARGET_FILE:slv_usb_tests>)
set_tests_properties(usb_tests PROPERTIES LABELS usb TIMEOUT 120 ENVIRONMENT SLV_UMOCKDEV_WRAPPER=${SLV_UMOCKDEV_WRAPPER})
