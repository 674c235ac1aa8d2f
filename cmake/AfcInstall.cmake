# Installation: the embeddable runtime (headers, afc::runtime, afc::runtime_io), the offline layers
# for programs that design or tune through the C++ API (afc::lmi, afc::design, afc::tuning: static
# libraries and their headers), the `afc` tool, CMake package files
# (find_package(afc COMPONENTS runtime runtime_io lmi design tuning)) and a pkg-config file for the
# header-only runtime. docs/embedding-and-custom-plants.md describes the components.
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

# One export set per offline layer, so that afcConfig.cmake loads (and finds the third-party
# libraries of) only the layers a consumer asks for. Their third-party libraries are PRIVATE to
# the static archives but still appear as $<LINK_ONLY:...> in the export: afcConfig.cmake
# recreates every one of them (CSDP::csdp, afc::suitesparse, PkgConfig::IPOPT, ...).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/lmi/include/ ${PROJECT_SOURCE_DIR}/design/include/
                  ${PROJECT_SOURCE_DIR}/tuning/include/
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT offline)
foreach(layer lmi design tuning)
  set_target_properties(afc_${layer} PROPERTIES EXPORT_NAME ${layer})
  string(SUBSTRING ${layer} 0 1 first)
  string(TOUPPER ${first} first)
  string(SUBSTRING ${layer} 1 -1 rest)
  install(TARGETS afc_${layer} EXPORT afc${first}${rest}Targets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT offline
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT afc${first}${rest}Targets NAMESPACE afc::
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/afc COMPONENT offline)
endforeach()

# The NLopt package afc was built with (the C++ build, see AfcDependencies.cmake), for the config.
set(AFC_NLOPT_TARGET ${NLOPT_LIBRARIES})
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
