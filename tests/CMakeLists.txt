# GoogleTest suites, one executable per layer (keeps the number of Eigen-heavy links small).
function(afc_add_test_suite name)
  cmake_parse_arguments(ARG "" "LABEL" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  afc_set_warnings(${name})
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       PROPERTIES LABELS "${ARG_LABEL}" DISCOVERY_TIMEOUT 60)
endfunction()

afc_add_test_suite(runtime_tests LABEL unit
  SOURCES runtime/grid_basis_test.cpp runtime/generalized_projection_test.cpp
          runtime/gp_robust_fnn_test.cpp runtime/sha256_test.cpp runtime/frozen_file_test.cpp
          runtime/blocks_test.cpp runtime/jet_test.cpp runtime/controller_facade_test.cpp
          runtime/seed_blocks_test.cpp runtime/all_schemes_test.cpp runtime/allocation_counter.cpp
  LIBS afc_runtime_io afc_design afc_examples)

# The embeddable core must build as C++17 with nothing but the standard library and Eigen.
add_test(NAME runtime_standalone_cxx17
         COMMAND ${CMAKE_CXX_COMPILER} -std=c++17 -fsyntax-only -Wall -Wextra -Wpedantic -Werror
                 -isystem ${EIGEN3_INCLUDE_DIR} -I${PROJECT_SOURCE_DIR}/runtime/include
                 ${CMAKE_CURRENT_SOURCE_DIR}/runtime/standalone_cxx17.cpp)
set_tests_properties(runtime_standalone_cxx17 PROPERTIES LABELS unit)

afc_add_test_suite(design_tests LABEL unit
  SOURCES design/lyapunov_test.cpp design/placement_test.cpp design/pendulum_test.cpp
          design/parameter_drift_test.cpp design/simulator_test.cpp design/riccati_test.cpp
          design/hinf_norm_test.cpp design/plants_test.cpp
          design/seed004_closed_loop_test.cpp design/seed003_closed_loop_test.cpp
          design/spr_test.cpp design/seed001_closed_loop_test.cpp
          design/seed002_closed_loop_test.cpp
  LIBS afc_design afc_examples)

afc_add_test_suite(lmi_tests LABEL unit SOURCES lmi/lmi_test.cpp LIBS afc_lmi afc_design)

afc_add_test_suite(integration_tests LABEL integration
  SOURCES integration/tune_replay_test.cpp integration/bad_config_test.cpp integration/solve_command_test.cpp
          integration/header_export_test.cpp integration/scenario_set_test.cpp
          integration/reproduce_command_test.cpp
  LIBS afc_cli)
target_compile_definitions(integration_tests PRIVATE AFC_BINARY="$<TARGET_FILE:afc>"
                           AFC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" AFC_CXX_COMPILER="${CMAKE_CXX_COMPILER}"
                           AFC_EIGEN_INCLUDE="${EIGEN3_INCLUDE_DIR}")
add_dependencies(integration_tests afc)

# The papers' examples (afc reproduce), label `reproduction`.
afc_add_test_suite(reproduction_tests LABEL reproduction
  SOURCES reproduction/reproductions_test.cpp LIBS afc_examples)
