# afc::examples — the papers' simulation examples as reproductions (`afc reproduce`), and the
# paper parameter sets that the tests and benchmarks share.
# The tuning targets: one file per seed example, globbed (src/targets/).
file(GLOB AFC_TUNING_TARGET_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/targets/*.cpp)
add_library(afc_examples STATIC
  src/common.cpp
  src/registry.cpp
  src/seed000.cpp
  src/seed001.cpp
  src/seed002.cpp
  src/seed003.cpp
  src/seed004.cpp
  ${AFC_TUNING_TARGET_SOURCES})
add_library(afc::examples ALIAS afc_examples)
target_include_directories(afc_examples PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(afc_examples PUBLIC afc_design afc_tuning)
afc_set_warnings(afc_examples)
