cmake_minimum_required(VERSION 3.25)
project(slv VERSION 0.1.0 DESCRIPTION "Dual-line-laser structured-light pipeline sensor" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# A device build is a cross build for the in-housing Cortex-M7 (cmake/toolchains/).
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  set(SLV_DEVICE_BUILD ON)
else()
  set(SLV_DEVICE_BUILD OFF)
endif()

option(SLV_BUILD_TESTS "Build the tests" ON)
option(SLV_BUILD_BENCHMARKS "Build the Google Benchmark programs (host only)" OFF)
option(SLV_BUILD_FUZZERS "Build the readers' libFuzzer targets (clang; the fuzz preset)" OFF)
if(SLV_BUILD_FUZZERS AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SLV_BUILD_FUZZERS needs clang's libFuzzer: configure with the fuzz preset")
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(SlvCompileOptions)

if(SLV_BUILD_TESTS OR SLV_BUILD_FUZZERS)
  enable_testing()
endif()

add_subdirectory(shared)
if(SLV_DEVICE_BUILD)
  add_subdirectory(firmware)
else()
  add_subdirectory(sdk)
  add_subdirectory(host-tools)
  # cmake --install: the SDK as a package (find_package(slv), slv::sdk).
  include(SlvPackage)
endif()
if(SLV_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(SLV_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
