# On-target test runs: a ctest that runs a semihosted Cortex-M7 ELF on QEMU's mps2-an500.
set(SLV_QEMU_RUN_M7 ${CMAKE_CURRENT_LIST_DIR}/qemu/run-m7.sh)
set(SLV_EXPECT_RESULT ${CMAKE_CURRENT_LIST_DIR}/expect-result.sh)
set(SLV_QEMU_TIMEOUT 600 CACHE STRING "Seconds one QEMU run may take before it counts as hung")

# slv_add_m7_test(<test-name> <target> [program args...]): passes iff the program exits 0.
function(slv_add_m7_test name target)
  add_test(NAME ${name} COMMAND bash ${SLV_QEMU_RUN_M7} -t ${SLV_QEMU_TIMEOUT} $<TARGET_FILE:${target}> ${ARGN})
  math(EXPR ctest_timeout "${SLV_QEMU_TIMEOUT} + 60")
  set_tests_properties(${name} PROPERTIES LABELS m7 TIMEOUT ${ctest_timeout})
endfunction()
