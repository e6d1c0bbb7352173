# The SDK as a CMake package (docs/sdk.md, "Getting started"): `cmake --install <build>` puts the
# SDK's and the shared core's static libraries, their headers and slvConfig.cmake under the
# prefix; another project then uses find_package(slv) and links slv::sdk. Host tools, tests and
# firmware are not installed.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(SLV_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/slv)

install(TARGETS slv_shared slv_sdk
        EXPORT slvTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# Both trees install into include/slv/ (their paths do not overlap). The SDK's headers under
# src/ are private and stay out.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/shared/include/ ${PROJECT_SOURCE_DIR}/sdk/include/
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp")
install(EXPORT slvTargets NAMESPACE slv:: FILE slvTargets.cmake DESTINATION ${SLV_INSTALL_CMAKEDIR})

configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/slvConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/slvConfig.cmake
                              INSTALL_DESTINATION ${SLV_INSTALL_CMAKEDIR})
# SameMajorVersion: find_package(slv 0.1) accepts any installed 0.y with y >= 1, never 1.x.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/slvConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/slvConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/slvConfigVersion.cmake
        DESTINATION ${SLV_INSTALL_CMAKEDIR})
