# The package test (tests/package/CMakeLists.txt), run by ctest as `cmake -P`: installs the build
# into a temporary prefix, moves the prefix (the package must not remember where it was installed),
# builds examples/ against it alone, and runs the examples on a recording rendered here.
cmake_minimum_required(VERSION 3.25)

function(fail)
  message(FATAL_ERROR "package test: ${ARGN}")
endfunction()

# run(NAME COMMAND...): the command's output (stdout and stderr merged) in NAME_output; fails
# with it unless the command exits 0.
function(run name)
  string(TIMESTAMP start "%s")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE out)
  string(TIMESTAMP end "%s")
  math(EXPR seconds "${end} - ${start}")
  if(NOT status EQUAL 0)
    string(JOIN " " command ${ARGN})
    fail("${name} exited with ${status}: ${command}\n${out}")
  endif()
  message(STATUS "${name}: ok (${seconds} s)")
  set(${name}_output "${out}" PARENT_SCOPE)
endfunction()

# The number in `text` after the regular expression `before` (which must occur once or more).
function(number_after out_var before text)
  if(NOT text MATCHES "${before}([0-9]+)")
    fail("no '${before}<number>' in:\n${text}")
  endif()
  set(${out_var} ${CMAKE_MATCH_1} PARENT_SCOPE)
endfunction()

foreach(var SLV_BUILD_DIR SLV_SOURCE_DIR SLV_WORK_DIR SLV_SIM SLV_CLOUD SLV_GENERATOR SLV_CXX_COMPILER)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    fail("${var} is not set (the test is defined in tests/package/CMakeLists.txt)")
  endif()
endforeach()
set(work ${SLV_WORK_DIR})
set(prefix ${work}/prefix)
file(REMOVE_RECURSE ${work})
file(MAKE_DIRECTORY ${work})
# Nothing from the environment may point find_package at another copy of the SDK.
foreach(var CMAKE_PREFIX_PATH slv_DIR slv_ROOT SLV_ROOT)
  unset(ENV{${var}})
endforeach()

# 1. Install, then move the prefix.
run(install ${CMAKE_COMMAND} --install ${SLV_BUILD_DIR} --prefix ${work}/staging)
file(RENAME ${work}/staging ${prefix})
file(GLOB config_files ${prefix}/*/cmake/slv/*.cmake)
foreach(name slvConfig.cmake slvConfigVersion.cmake slvTargets.cmake)
  if(NOT config_files MATCHES "/${name}(;|$)")
    fail("the install has no ${name} (found: ${config_files})")
  endif()
endforeach()
foreach(file libslv_sdk.a libslv_shared.a)
  file(GLOB found ${prefix}/*/${file})
  if(NOT found)
    fail("the install has no ${file}")
  endif()
endforeach()
foreach(header slv/extraction/sensor_extractor.hpp slv/stripe/result.hpp slv/recording/recording_reader.hpp)
  if(NOT EXISTS ${prefix}/include/${header})
    fail("the install has no include/${header}")
  endif()
endforeach()
if(EXISTS ${prefix}/bin)
  fail("the install has a bin/: the host tools are not part of the package")
endif()
foreach(file IN LISTS config_files)
  file(READ ${file} text)
  foreach(path ${work}/staging ${SLV_SOURCE_DIR} ${SLV_BUILD_DIR})
    string(FIND "${text}" "${path}" at)
    if(NOT at EQUAL -1)
      fail("${file} names ${path}: the installed package must not point into the build or the install's old place")
    endif()
  endforeach()
endforeach()

# 2. The version file: SameMajorVersion refuses 1.0 ...
file(WRITE ${work}/version-probe/CMakeLists.txt
     "cmake_minimum_required(VERSION 3.25)\nproject(probe LANGUAGES NONE)\nfind_package(slv 1.0 REQUIRED)\n")
execute_process(COMMAND ${CMAKE_COMMAND} -S ${work}/version-probe -B ${work}/version-probe/build -DCMAKE_PREFIX_PATH=${prefix}
                RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(status EQUAL 0 OR NOT out MATCHES "version: 0\\.")
  fail("find_package(slv 1.0) should fail naming the installed 0.x version (exit ${status}):\n${out}")
endif()
# ... and takes 0.0 (an older minor of the same major). Neither ExactVersion nor SameMinorVersion
# would; AnyNewerVersion differs from SameMajorVersion only for a request of an older major, which
# 0.x cannot make. (CXX: the config's find_dependency(Threads) needs a language, as any user has.)
file(WRITE ${work}/version-probe-0.0/CMakeLists.txt
     "cmake_minimum_required(VERSION 3.25)\nproject(probe LANGUAGES CXX)\nfind_package(slv 0.0 REQUIRED CONFIG)\n"
     "if(NOT TARGET slv::sdk)\n  message(FATAL_ERROR \"no slv::sdk\")\nendif()\n")
run(version_probe ${CMAKE_COMMAND} -S ${work}/version-probe-0.0 -B ${work}/version-probe-0.0/build -DCMAKE_PREFIX_PATH=${prefix})

# 3. examples/ against the prefix alone (no package registry, no environment).
string(TOUPPER "${SLV_BUILD_TYPE}" config)
set(configure_args
    -S ${SLV_SOURCE_DIR}/examples -B ${work}/build -G ${SLV_GENERATOR}
    -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF
    -DCMAKE_EXPORT_COMPILE_COMMANDS=ON
    -DCMAKE_CXX_COMPILER=${SLV_CXX_COMPILER}
    -DCMAKE_BUILD_TYPE=${SLV_BUILD_TYPE}
    "-DCMAKE_CXX_FLAGS=${SLV_CXX_FLAGS}"
    "-DCMAKE_EXE_LINKER_FLAGS=${SLV_EXE_LINKER_FLAGS}")
if(config)
  list(APPEND configure_args "-DCMAKE_CXX_FLAGS_${config}=${SLV_CXX_FLAGS_CONFIG}")
endif()
run(configure ${CMAKE_COMMAND} ${configure_args})
load_cache(${work}/build READ_WITH_PREFIX examples_ slv_DIR)
file(GLOB expected_dir ${prefix}/*/cmake/slv)
if(NOT examples_slv_DIR STREQUAL expected_dir)
  fail("examples/ found slv in '${examples_slv_DIR}', not in the test's prefix (${expected_dir})")
endif()
run(build ${CMAKE_COMMAND} --build ${work}/build --parallel 1)
# The examples' compile and link lines use the prefix's headers and libraries, never the tree's:
# no path in them (normalised, so that examples/../sdk counts) leads into the source tree outside
# examples/, or into the build tree outside this test's work directory.
file(GLOB_RECURSE build_files ${work}/build/build.ninja ${work}/build/compile_commands.json ${work}/build/link.txt
     ${work}/build/flags.make)
if(NOT build_files)
  fail("no build files to check in ${work}/build")
endif()
foreach(file IN LISTS build_files)
  file(READ ${file} text)
  string(REGEX MATCHALL "/[^ \"';:$]+" paths "${text}")
  foreach(path IN LISTS paths)
    cmake_path(IS_PREFIX SLV_SOURCE_DIR "${path}" NORMALIZE in_source)
    cmake_path(IS_PREFIX SLV_BUILD_DIR "${path}" NORMALIZE in_build)
    cmake_path(IS_PREFIX work "${path}" NORMALIZE in_work)
    set(examples_dir ${SLV_SOURCE_DIR}/examples)
    cmake_path(IS_PREFIX examples_dir "${path}" NORMALIZE in_examples)
    if((in_source AND NOT in_examples AND NOT in_work) OR (in_build AND NOT in_work))
      fail("${file} uses ${path}: examples/ must be built against the installed package alone")
    endif()
  endforeach()
endforeach()

# 4. A small recording: the straight-pipe survey's first 20 frames (with its DVL lines and IMU samples).
set(frames 20)
run(render ${SLV_SIM} --preset straight-pipe --max-frames ${frames} -o ${work}/survey)

# 5. The example: one line per frame, features where the extraction found them, a cloud.
run(example ${work}/build/slv_example_recording_to_cloud ${work}/survey.slvrec ${work}/survey.ply)
# The output's ';' would split CMake lists: read it with '|' in their place.
string(REPLACE ";" "|" example_text "${example_output}")
string(REGEX MATCHALL "(^|\n)frame [0-9]+ t=[0-9]+ us: [^\n]*" frame_lines "${example_text}")
list(LENGTH frame_lines frame_line_count)
if(NOT frame_line_count EQUAL frames)
  fail("${frame_line_count} frame lines for ${frames} frames:\n${example_output}")
endif()
string(REGEX MATCHALL "pipe features found\\| centroid \\([0-9.]+, [0-9.]+\\) px\\| p1l \\(" feature_lines "${example_text}")
list(LENGTH feature_lines feature_line_count)
number_after(summary_features "with the pipe's features: " "${example_output}")
if(feature_line_count EQUAL 0 OR NOT feature_line_count EQUAL summary_features)
  fail("${feature_line_count} frames printed with features, the summary says ${summary_features}:\n${example_output}")
endif()
string(REGEX MATCHALL "\\| [0-9]+ points\n" point_lines "${example_text}")
set(points_summed 0)
foreach(line IN LISTS point_lines)
  number_after(n "\\| " "${line}")
  math(EXPR points_summed "${points_summed} + ${n}")
endforeach()
number_after(points "\npoints: " "${example_output}")
if(points EQUAL 0 OR NOT points EQUAL points_summed)
  fail("the example wrote ${points} points, its frames printed ${points_summed}:\n${example_output}")
endif()
if(NOT EXISTS ${work}/survey.ply)
  fail("the example did not write ${work}/survey.ply")
endif()

# 6. The cloud reads back with the SDK's reader, with every point.
run(read_cloud ${work}/build/slv_example_read_cloud ${work}/survey.ply)
number_after(points_read ": " "${read_cloud_output}")
if(NOT points_read EQUAL points)
  fail("the cloud holds ${points_read} points, the example wrote ${points}:\n${read_cloud_output}")
endif()

# 7. The same points, bit for bit, as slv-cloud's (the SDK's recording_to_cloud) with the same
#    poses: the example's step-by-step loop is the SDK's pipeline, not an approximation of it.
run(slv_cloud ${SLV_CLOUD} -q ${work}/survey.slvrec --pose fused --no-anchor -o ${work}/tool.ply)
number_after(tool_points "-> " "${slv_cloud_output}")
if(NOT tool_points EQUAL points)
  fail("slv-cloud made ${tool_points} points of the recording, the example ${points}")
endif()
math(EXPR data_bytes "${points} * 42")  # kCloudRecordBytes (docs/point-cloud-format.md)
foreach(name survey tool)
  file(SIZE ${work}/${name}.ply size)
  math(EXPR offset "${size} - ${data_bytes}")
  file(READ ${work}/${name}.ply data OFFSET ${offset} HEX)
  string(SHA256 ${name}_hash "${data}")
endforeach()
if(NOT survey_hash STREQUAL tool_hash)
  fail("the example's points differ from slv-cloud's (${work}/survey.ply, ${work}/tool.ply)")
endif()

# 8. Bad input: a missing recording is an error naming it, not a crash.
execute_process(COMMAND ${work}/build/slv_example_recording_to_cloud ${work}/missing.slvrec ${work}/missing.ply
                RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(NOT status EQUAL 1 OR NOT out MATCHES "missing\\.slvrec")
  fail("a missing recording gave exit ${status}, not 1 with its name:\n${out}")
endif()
message(STATUS "package test: ${frames} frames, ${summary_features} with features, ${points} points, as slv-cloud's")
