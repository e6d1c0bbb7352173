# The SDK as a package (docs/sdk.md, "Getting started"): this build installed into a temporary
# prefix, examples/ configured and built against that prefix alone, then run on a recording
# rendered at test time (package_test.cmake). Needs the SDK's libraries and the two tools built
# (a full build; cmake --install does not build).
set(slv_package_work ${CMAKE_CURRENT_BINARY_DIR}/work)
# The examples are built with this build's compiler and flags (a sanitizer build's libraries need
# the sanitizer's runtime in every program linked with them).
string(TOUPPER "${CMAKE_BUILD_TYPE}" slv_build_type_upper)
add_test(NAME package_examples
         COMMAND ${CMAKE_COMMAND}
                 -DSLV_BUILD_DIR=${PROJECT_BINARY_DIR}
                 -DSLV_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DSLV_WORK_DIR=${slv_package_work}
                 -DSLV_SIM=$<TARGET_FILE:slv-sim>
                 -DSLV_CLOUD=$<TARGET_FILE:slv-cloud>
                 -DSLV_GENERATOR=${CMAKE_GENERATOR}
                 -DSLV_CXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -DSLV_BUILD_TYPE=${CMAKE_BUILD_TYPE}
                 "-DSLV_CXX_FLAGS=${CMAKE_CXX_FLAGS}"
                 "-DSLV_CXX_FLAGS_CONFIG=${CMAKE_CXX_FLAGS_${slv_build_type_upper}}"
                 "-DSLV_EXE_LINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/package_test.cmake)
set_tests_properties(package_examples PROPERTIES LABELS package TIMEOUT 600)
