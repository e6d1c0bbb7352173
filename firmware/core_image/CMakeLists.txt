# slv_core_image: the firmware image of the extraction core (no heap, no exceptions, no RTTI).
add_executable(slv_core_image main.cpp)
target_link_libraries(slv_core_image PRIVATE slv_shared slv_board_image slv_warnings slv_embedded_rules)

# The image must contain no heap, operator new/delete or exception machinery: fail the build.
add_custom_command(TARGET slv_core_image POST_BUILD
  COMMAND ${CMAKE_COMMAND} -DNM=${SLV_ARM_NM} -DELF=$<TARGET_FILE:slv_core_image>
          -P ${PROJECT_SOURCE_DIR}/cmake/CheckNoHeapNoThrow.cmake
  VERBATIM)

if(SLV_BUILD_TESTS)
  add_test(NAME check_no_heap_no_throw_core_image
           COMMAND ${CMAKE_COMMAND} -DNM=${SLV_ARM_NM} -DELF=$<TARGET_FILE:slv_core_image>
                   -P ${PROJECT_SOURCE_DIR}/cmake/CheckNoHeapNoThrow.cmake)
  set_tests_properties(check_no_heap_no_throw_core_image PROPERTIES LABELS build-check)
  # The image boots on QEMU (vector table, .data copy, own stack) and runs one extraction.
  slv_add_m7_test(core_image_m7 slv_core_image)
endif()
