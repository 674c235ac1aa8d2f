# afc::tuning — tunable spaces, simulated costs and optimiser back ends (NLopt, Ipopt, Ceres) and
# the identification of consequent parameters (SuiteSparse). One source file per component; the
# list is globbed so that a new component needs no edit here.
file(GLOB AFC_TUNING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(afc_tuning STATIC ${AFC_TUNING_SOURCES})
add_library(afc::tuning ALIAS afc_tuning)
target_include_directories(afc_tuning PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(afc_tuning PUBLIC afc_design
                      PRIVATE ${NLOPT_LIBRARIES} PkgConfig::IPOPT Ceres::ceres afc::suitesparse
                              Threads::Threads)
afc_set_warnings(afc_tuning)
