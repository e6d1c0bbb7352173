# Build checks of the device build, and their self-tests: each check is also run on a
# deliberate violation and must fail there, so a check that silently passes everything is caught.

# No floating point in the shared core: part of the build (ALL), re-run when the library changes.
set(no_float_stamp ${CMAKE_CURRENT_BINARY_DIR}/no-float-shared.stamp)
set(no_float_check ${CMAKE_COMMAND} -DOBJDUMP=${SLV_ARM_OBJDUMP} -DNM=${SLV_ARM_NM})
add_custom_command(OUTPUT ${no_float_stamp}
  COMMAND ${no_float_check} -DFILE=$<TARGET_FILE:slv_shared> -P ${PROJECT_SOURCE_DIR}/cmake/CheckNoFloat.cmake
  COMMAND ${CMAKE_COMMAND} -E touch ${no_float_stamp}
  DEPENDS slv_shared ${PROJECT_SOURCE_DIR}/cmake/CheckNoFloat.cmake
  COMMENT "Checking libslv_shared.a for floating-point instructions"
  VERBATIM)
add_custom_target(check-no-float ALL DEPENDS ${no_float_stamp})

# Deliberate violations (never linked into anything real).
add_library(slv_violation_float STATIC violation_float.c)
add_executable(slv_violation_heap violation_heap.cpp)
# A source option comes after the image's -fno-exceptions on the command line, and so wins.
set_source_files_properties(violation_heap.cpp PROPERTIES COMPILE_OPTIONS -fexceptions)
# The image script defines no heap start, so malloc would not even link: give it one here, the
# point is to see the nm check reject the result.
target_link_options(slv_violation_heap PRIVATE -Wl,--defsym=end=0x60000000)
target_link_libraries(slv_violation_heap PRIVATE slv_board_image)

# Board self-tests: deliberate faults, exit status, the semihosting memory layout.
add_executable(slv_board_selftest board_selftest.c)
target_link_libraries(slv_board_selftest PRIVATE slv_board_semihosted)

if(NOT SLV_BUILD_TESTS)
  return()
endif()

set(expect bash ${SLV_EXPECT_RESULT})
set(run_m7 bash ${SLV_QEMU_RUN_M7} -t 60)

add_test(NAME check_no_float_shared
         COMMAND ${no_float_check} -DFILE=$<TARGET_FILE:slv_shared> -P ${PROJECT_SOURCE_DIR}/cmake/CheckNoFloat.cmake)
add_test(NAME check_no_float_selftest
         COMMAND ${expect} -s nonzero -m "CheckNoFloat FAILED" -m "scale_by_pi: [0-9a-f]+:.vmul.f32" -m "calls __aeabi_"
                 -- ${no_float_check} -DFILE=$<TARGET_FILE:slv_violation_float> -P ${PROJECT_SOURCE_DIR}/cmake/CheckNoFloat.cmake)
add_test(NAME check_no_heap_no_throw_selftest
         COMMAND ${expect} -s nonzero -m "CheckNoHeapNoThrow FAILED" -m "^ +malloc " -m "^ +_Znwj " -m "^ +_ZdlPvj? "
                 -m "^ +__cxa_throw " -m "^ +_sbrk "
                 -- ${CMAKE_COMMAND} -DNM=${SLV_ARM_NM} -DELF=$<TARGET_FILE:slv_violation_heap>
                    -P ${PROJECT_SOURCE_DIR}/cmake/CheckNoHeapNoThrow.cmake)
set_tests_properties(check_no_float_shared check_no_float_selftest check_no_heap_no_throw_selftest
                     PROPERTIES LABELS build-check)

# Fault handlers: exit status 128 + exception number, and a report naming the fault.
foreach(fault usage:134:UsageFault bus:133:BusFault hard:131:HardFault divzero:134:UsageFault nmi:130:NMI
              "irq:144:unexpected interrupt")
  string(REPLACE ":" ";" fault "${fault}")
  list(GET fault 0 kind)
  list(GET fault 1 status)
  list(GET fault 2 name)
  add_test(NAME board_fault_${kind}
           COMMAND ${expect} -s ${status} -m "FAULT: ${name} \\(exception" -- ${run_m7} $<TARGET_FILE:slv_board_selftest> ${kind})
  set_tests_properties(board_fault_${kind} PROPERTIES LABELS "m7;board" TIMEOUT 120)
endforeach()
add_test(NAME board_exit_status COMMAND ${expect} -s 42 -m "exit 42" -- ${run_m7} $<TARGET_FILE:slv_board_selftest> exit 42)
add_test(NAME board_timeout COMMAND ${expect} -s 124 -m "TIMEOUT after 3 s"
                                -- bash ${SLV_QEMU_RUN_M7} -t 3 $<TARGET_FILE:slv_board_selftest> hang)
slv_add_m7_test(board_semihosting_memory slv_board_selftest memory)
set_tests_properties(board_exit_status board_timeout PROPERTIES LABELS "m7;board" TIMEOUT 120)
set_tests_properties(board_semihosting_memory PROPERTIES LABELS "m7;board")
