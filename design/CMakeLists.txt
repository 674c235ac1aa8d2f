# afc::design — offline engineering: matrix-equation solvers, plants, simulator, metrics.
add_library(afc_design STATIC
  src/care_sign.cpp
  src/coupled_pendulums.cpp
  src/dare_doubling.cpp
  src/equation_plant.cpp
  src/flexible_joint.cpp
  src/gp_robust_fnn_design.cpp
  src/gyroscope.cpp
  src/hinf_norm.cpp
  src/inverted_pendulum.cpp
  src/lmi_gains.cpp
  src/lyapunov.cpp
  src/placement.cpp
  src/plant.cpp
  src/quasi_triangular.cpp
  src/real_schur.cpp
  src/schur_reorder.cpp
  src/separation.cpp
  src/small_schur.cpp
  src/robots.cpp
  src/riccati.cpp
  src/scenario.cpp
  src/spr.cpp)
add_library(afc::design ALIAS afc_design)
target_include_directories(afc_design PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(afc_design PUBLIC afc_runtime afc_runtime_io afc_lmi PRIVATE LAPACK::LAPACK)
target_link_libraries(afc_design PRIVATE PkgConfig::MUPARSER)
afc_set_warnings(afc_design)
