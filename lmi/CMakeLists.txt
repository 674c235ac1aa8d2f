# afc::lmi — matrix-inequality certificates (the CSDP modelling layer comes with its own issue).
add_library(afc_lmi STATIC src/definiteness.cpp)
add_library(afc::lmi ALIAS afc_lmi)
target_include_directories(afc_lmi PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(afc_lmi PUBLIC Eigen3::Eigen)
afc_set_warnings(afc_lmi)
