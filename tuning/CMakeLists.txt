# afc::tuning — tunable spaces, simulated costs and optimiser back ends (NLopt so far).
add_library(afc_tuning STATIC
  src/bounded_search.cpp
  src/gp_robust_fnn_tuning.cpp
  src/tunable.cpp)
add_library(afc::tuning ALIAS afc_tuning)
target_include_directories(afc_tuning PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(afc_tuning PUBLIC afc_design PRIVATE ${NLOPT_LIBRARIES} Threads::Threads)
afc_set_warnings(afc_tuning)
