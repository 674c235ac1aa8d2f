# GoogleTest suites, one executable per layer (keeps the number of Eigen-heavy links small).
# With AFC_UNITY_BUILD (CI: scripts/run-tests.sh) each suite is compiled in batches of a few
# files (cmake/AfcUnityBuild.cmake), so a helper in an anonymous namespace must have a name that no
# other file of the same suite uses; `AFC_UNITY_BUILD=1 bash scripts/build.sh` checks it.
function(afc_add_test_suite name)
  cmake_parse_arguments(ARG "" "LABEL" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  afc_set_warnings(${name})
  afc_set_unity_build(${name})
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
          design/seed002_closed_loop_test.cpp design/lmi_gains_test.cpp
          design/equation_plant_test.cpp runtime/allocation_counter.cpp
          design/sim_metrics_test.cpp design/small_schur_test.cpp design/schur_reorder_test.cpp
          design/care_sign_test.cpp
          design/separation_test.cpp
  LIBS afc_design afc_examples)
# Tests of internal building blocks (design/src/*.hpp) next to the public API's.
target_include_directories(design_tests PRIVATE ${PROJECT_SOURCE_DIR}/design/src)

afc_add_test_suite(lmi_tests LABEL unit SOURCES lmi/lmi_test.cpp LIBS afc_lmi afc_design)

# The tuning layer: one *_test.cpp per component, globbed so that a component adds its test file
# without editing this list.
file(GLOB AFC_TUNING_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tuning/*_test.cpp)
if(AFC_TUNING_TEST_SOURCES)
  afc_add_test_suite(tuning_tests LABEL unit SOURCES ${AFC_TUNING_TEST_SOURCES}
    LIBS afc_tuning afc_examples Ceres::ceres)
endif()

afc_add_test_suite(integration_tests LABEL integration
  SOURCES integration/tune_replay_test.cpp integration/bad_config_test.cpp integration/solve_command_test.cpp
          integration/header_export_test.cpp integration/scenario_set_test.cpp
          integration/reproduce_command_test.cpp integration/fll_export_test.cpp
          integration/example_tune_test.cpp integration/crash_safe_tune_test.cpp
          integration/report_test.cpp
          integration/equation_plant_config_test.cpp integration/csv_export_test.cpp
          integration/design_command_test.cpp integration/cli_help_test.cpp
          integration/config_location_test.cpp integration/warm_start_config_test.cpp
          integration/example_replay_test.cpp integration/path_tunable_test.cpp
          integration/scheme_config_test.cpp
          integration/plant_config_test.cpp
  LIBS afc_cli)
target_compile_definitions(integration_tests PRIVATE AFC_BINARY="$<TARGET_FILE:afc>"
                           AFC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" AFC_CXX_COMPILER="${CMAKE_CXX_COMPILER}"
                           AFC_EIGEN_INCLUDE="${EIGEN3_INCLUDE_DIR}")
add_dependencies(integration_tests afc)
# fuzzylite (libfuzzylite-dev), the peer that the FLL export is checked against; SYSTEM so that its
# headers do not trip afc's warnings.
find_library(FUZZYLITE_LIBRARY fuzzylite REQUIRED)
find_path(FUZZYLITE_INCLUDE_DIR fl/fuzzylite.h REQUIRED)
target_include_directories(integration_tests SYSTEM PRIVATE ${FUZZYLITE_INCLUDE_DIR})
target_link_libraries(integration_tests PRIVATE ${FUZZYLITE_LIBRARY})

# The papers' examples (afc reproduce), label `reproduction`.
afc_add_test_suite(reproduction_tests LABEL reproduction
  SOURCES reproduction/reproductions_test.cpp LIBS afc_examples)

# The bad-input catalogue (tests/bad_input/catalogue.json, docs/reliability.md), label `bad_input`:
# one driver runs the afc binary on every case. Discovered when ctest runs, so that a case added to
# the catalogue is picked up without rebuilding.
add_executable(bad_input_tests bad_input/bad_input_test.cpp)
target_link_libraries(bad_input_tests PRIVATE afc_runtime_io GTest::gtest_main)
target_include_directories(bad_input_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
afc_set_warnings(bad_input_tests)
target_compile_definitions(bad_input_tests PRIVATE AFC_BINARY="$<TARGET_FILE:afc>"
                           AFC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(bad_input_tests afc)
gtest_discover_tests(bad_input_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                     DISCOVERY_MODE PRE_TEST PROPERTIES LABELS bad_input DISCOVERY_TIMEOUT 60)

# Writes the catalogue's frozen base files of the schemes `afc tune` does not produce (run by hand;
# see the file's comment).
add_executable(bad_input_make_base_files EXCLUDE_FROM_ALL bad_input/make_base_files.cpp)
target_link_libraries(bad_input_make_base_files PRIVATE afc_runtime_io afc_examples)
afc_set_warnings(bad_input_make_base_files)

# The soak (tests/soak, docs/reliability.md), label `soak`: 10^7 steps of every projection-based
# scheme under adversarial bounded inputs (AFC_SOAK_STEPS overrides the count).
add_executable(soak_tests soak/soak_test.cpp)
target_link_libraries(soak_tests PRIVATE afc_examples GTest::gtest_main)
target_include_directories(soak_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
afc_set_warnings(soak_tests)
gtest_discover_tests(soak_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                     PROPERTIES LABELS soak TIMEOUT 900 DISCOVERY_TIMEOUT 60)

# The installed package: cmake --install, find_package(afc) from examples/embed, pkg-config.
add_test(NAME embed_installed_package
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/embed_installed_package.sh
                 ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(embed_installed_package PROPERTIES LABELS integration TIMEOUT 300
                     ENVIRONMENT "CXX=${CMAKE_CXX_COMPILER}")
# A user's own plant tuned through the installed C++ tuning API (examples/custom_plant).
add_test(NAME custom_plant_installed
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/custom_plant_installed.sh
                 ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(custom_plant_installed PROPERTIES LABELS integration TIMEOUT 300
                     ENVIRONMENT "CXX=${CMAKE_CXX_COMPILER}")
