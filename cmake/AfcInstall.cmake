# Installation: the embeddable runtime (headers, afc::runtime, afc::runtime_io), the `afc` tool,
# CMake package files (find_package(afc COMPONENTS runtime runtime_io)) and a pkg-config file for
# the header-only runtime.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/runtime/include/ ${PROJECT_SOURCE_DIR}/runtime/io/include/
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT runtime)
install(TARGETS afc_runtime afc_runtime_io EXPORT afcTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS afc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT tools)
install(EXPORT afcTargets NAMESPACE afc:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/afc
        COMPONENT runtime)

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/afcConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/afcConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/afc)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/afcConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/afcConfig.cmake ${PROJECT_BINARY_DIR}/afcConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/afc COMPONENT runtime)

configure_file(${PROJECT_SOURCE_DIR}/cmake/afc-runtime.pc.in
               ${PROJECT_BINARY_DIR}/afc-runtime.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/afc-runtime.pc
        DESTINATION ${CMAKE_INSTALL_DATADIR}/pkgconfig COMPONENT runtime)
