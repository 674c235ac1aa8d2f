# afc::lmi — LMI modelling on CSDP with independent verification of every certificate.
add_library(afc_lmi STATIC src/control_lmis.cpp src/definiteness.cpp src/expression.cpp src/problem.cpp)
add_library(afc::lmi ALIAS afc_lmi)
target_include_directories(afc_lmi PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(afc_lmi PUBLIC Eigen3::Eigen PRIVATE CSDP::csdp)
afc_set_warnings(afc_lmi)
