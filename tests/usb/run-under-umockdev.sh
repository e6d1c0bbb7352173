#!/bin/sh
# ctest's runner of the USB tests: umockdev's preload library (the fake sysfs and device nodes) in
# front of the test program. In a sanitizer build that library comes before AddressSanitizer's
# runtime, which ASan refuses unless told the order is meant.
ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}verify_asan_link_order=0"
export ASAN_OPTIONS
exec "$SLV_UMOCKDEV_WRAPPER" "$@"
