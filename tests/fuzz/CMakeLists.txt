# Fuzz targets for every reader of outside data (docs/robustness.md). Each target_*.cpp defines
# LLVMFuzzerTestOneInput. With SLV_BUILD_FUZZERS (the `fuzz` preset, clang) each becomes a libFuzzer
# program and a bounded run under ctest; in the other host builds each is linked with
# replay_main.cpp and ctest replays its seed corpus (corpus/<name>/), so every build checks them.
set(SLV_FUZZ_CORPUS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
set(SLV_FUZZ_SECONDS 10 CACHE STRING "Seconds each fuzzer runs under ctest (fuzz preset)")

# name, the libraries it reads with, the largest input it is given (bytes)
function(slv_add_fuzz_target name max_len)
  set(source ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cpp)
  if(SLV_BUILD_FUZZERS)
    add_executable(slv_fuzz_${name} ${source})
    target_link_options(slv_fuzz_${name} PRIVATE -fsanitize=fuzzer)
    add_test(NAME fuzz_${name}
             COMMAND ${PROJECT_SOURCE_DIR}/cmake/run-fuzzer.sh $<TARGET_FILE:slv_fuzz_${name}> ${SLV_FUZZ_SECONDS}
                     ${max_len} ${CMAKE_CURRENT_BINARY_DIR}/work/${name} ${SLV_FUZZ_CORPUS_DIR}/${name})
    add_dependencies(slv_fuzzers slv_fuzz_${name})
  else()
    add_executable(slv_fuzz_${name} ${source} ${CMAKE_CURRENT_SOURCE_DIR}/replay_main.cpp)
    add_test(NAME fuzz_corpus_${name} COMMAND slv_fuzz_${name} ${SLV_FUZZ_CORPUS_DIR}/${name})
  endif()
  target_link_libraries(slv_fuzz_${name} PRIVATE ${ARGN})
endfunction()

if(SLV_BUILD_FUZZERS)
  add_custom_target(slv_fuzzers)
endif()

slv_add_fuzz_target(recording 65536 slv_sdk)
slv_add_fuzz_target(sidecar 65536 slv_sdk)
slv_add_fuzz_target(calibration 16384 slv_sdk)
slv_add_fuzz_target(pgm 16384 slv_sdk)
slv_add_fuzz_target(dvl_json 4096 slv_sdk)
slv_add_fuzz_target(dvl_serial 1024 slv_sdk)
slv_add_fuzz_target(cloud 8192 slv_sdk)
slv_add_fuzz_target(compact_table 40000 slv_shared)
slv_add_fuzz_target(commands 4096 slv_shared)
slv_add_fuzz_target(scene 16384 slv_simulator)
slv_add_fuzz_target(packet_parser 32768 slv_shared)
slv_add_fuzz_target(stream_decoder 32768 slv_sdk)
slv_add_fuzz_target(usb_link 16384 slv_sdk)
slv_add_fuzz_target(usb_byte_queue 16384 slv_sdk)

# Writes corpus/ anew from the product's own writers (run by hand when a format changes).
add_executable(slv_make_fuzz_seeds make_fuzz_seeds.cpp)
target_link_libraries(slv_make_fuzz_seeds PRIVATE slv_sdk slv_simulator slv_shared)
