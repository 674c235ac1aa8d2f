# Every third-party library afc uses, found the way ../shared/DEPENDENCIES.md verified on Debian 12.
# Each find states which layer needs it; see docs/dependencies.md for why each one is there.
find_package(PkgConfig REQUIRED)

# runtime (headers only) and everything above it.
find_package(Eigen3 3.4 REQUIRED CONFIG)
# design: ordered (generalised) Schur forms for the Riccati solvers (resolves to OpenBLAS).
find_package(LAPACK REQUIRED)
# lmi: the SDP solver CSDP (libsdp-dev; ../shared/DEPENDENCIES.md section 5 says why CSDP).
find_path(CSDP_INCLUDE_DIR csdp/declarations.h REQUIRED)
find_library(CSDP_LIBRARY sdp REQUIRED)
add_library(CSDP::csdp INTERFACE IMPORTED)
target_include_directories(CSDP::csdp SYSTEM INTERFACE ${CSDP_INCLUDE_DIR})
target_link_libraries(CSDP::csdp INTERFACE ${CSDP_LIBRARY} LAPACK::LAPACK m)
# runtime/io: the frozen parameter file.
find_package(nlohmann_json 3.11 REQUIRED CONFIG)
# design: muparser compiles the equations of user-defined plants (plant type "equations") to
# bytecode. Linked as the imported target PkgConfig::MUPARSER, which afcConfig.cmake recreates
# on the consumer's machine (no path of this machine is exported).
pkg_check_modules(MUPARSER REQUIRED IMPORTED_TARGET muparser)
# tuning: derivative-free and global optimisers. Pin the C++ build (with StoGO/AGS).
find_package(NLopt 2.7 REQUIRED CONFIG HINTS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx)
# tuning: Ipopt (interior point, exact or finite-difference gradients). pkg-config only; kept out
# of public headers (the adapter is one source file).
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
# tuning: Ceres (Levenberg-Marquardt on residual time series; ceres::Jet for forward-mode AD).
find_package(Ceres 2.1 REQUIRED CONFIG)
# tuning: sparse least squares for the identification of consequent parameters (SPQR, CHOLMOD).
# SuiteSparse 5 ships no CMake or pkg-config files: headers in /usr/include/suitesparse.
find_path(SUITESPARSE_INCLUDE_DIR SuiteSparseQR.hpp PATH_SUFFIXES suitesparse REQUIRED)
find_library(SPQR_LIBRARY spqr REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)
add_library(afc::suitesparse INTERFACE IMPORTED)
target_include_directories(afc::suitesparse SYSTEM INTERFACE ${SUITESPARSE_INCLUDE_DIR})
target_link_libraries(afc::suitesparse INTERFACE ${SPQR_LIBRARY} ${CHOLMOD_LIBRARY}
                      ${SUITESPARSECONFIG_LIBRARY} LAPACK::LAPACK)
# tuning: parallel evaluation of scenarios.
find_package(Threads REQUIRED)
# cli: YAML configs and the command line.
find_package(yaml-cpp 0.7 REQUIRED CONFIG)
find_package(CLI11 2.1 REQUIRED CONFIG)

if(AFC_BUILD_TESTS)
  find_package(GTest 1.12 REQUIRED CONFIG)
  include(GoogleTest)
endif()
if(AFC_BUILD_BENCH)
  find_package(benchmark 1.7 REQUIRED CONFIG)
endif()
