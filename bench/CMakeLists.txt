# Google Benchmark programs and side-by-side comparisons with peers; results in docs/performance.md.
add_executable(runtime_bench runtime_bench.cpp)
target_link_libraries(runtime_bench PRIVATE afc_design benchmark::benchmark_main)
afc_set_warnings(runtime_bench)

# SLICOT (GPL-2+, libslicot-dev) is used only here, as the reference the solvers are measured against.
find_library(SLICOT_LIBRARY slicot REQUIRED)
add_library(SLICOT::slicot INTERFACE IMPORTED)
target_link_libraries(SLICOT::slicot INTERFACE ${SLICOT_LIBRARY} LAPACK::LAPACK)
add_executable(solvers_vs_slicot solvers_vs_slicot.cpp)
target_link_libraries(solvers_vs_slicot PRIVATE afc_design SLICOT::slicot)
afc_set_warnings(solvers_vs_slicot)

add_executable(lmi_bench lmi_bench.cpp)
target_link_libraries(lmi_bench PRIVATE afc_lmi benchmark::benchmark_main)
afc_set_warnings(lmi_bench)

# fuzzylite 6 (libfuzzylite-dev) is used only here, as the peer afc's fuzzy inference is measured
# against. Its headers are included as SYSTEM so that they do not trip afc's warning set.
find_library(FUZZYLITE_LIBRARY fuzzylite REQUIRED)
find_path(FUZZYLITE_INCLUDE_DIR fl/fuzzylite.h REQUIRED)
add_library(fuzzylite::fuzzylite INTERFACE IMPORTED)
target_include_directories(fuzzylite::fuzzylite SYSTEM INTERFACE ${FUZZYLITE_INCLUDE_DIR})
target_link_libraries(fuzzylite::fuzzylite INTERFACE ${FUZZYLITE_LIBRARY})
add_executable(compare_fuzzylite compare_fuzzylite.cpp)
target_link_libraries(compare_fuzzylite PRIVATE afc::runtime fuzzylite::fuzzylite)
afc_set_warnings(compare_fuzzylite)

# step() of every scheme, on the tests' parameter fixtures.
add_executable(scheme_step_bench scheme_step_bench.cpp)
target_link_libraries(scheme_step_bench PRIVATE afc_examples benchmark::benchmark_main)
afc_set_warnings(scheme_step_bench)

# Closed-loop throughput of every reproduction.
add_executable(closed_loop_bench closed_loop_bench.cpp)
target_link_libraries(closed_loop_bench PRIVATE afc_examples benchmark::benchmark_main)
afc_set_warnings(closed_loop_bench)

# The tuned controllers against the papers' own values (plain executable; docs/tuning-results.md).
add_executable(tuning_vs_paper tuning_vs_paper.cpp)
target_link_libraries(tuning_vs_paper PRIVATE afc_examples)
afc_set_warnings(tuning_vs_paper)

# Evaluations per second of the tuning engine and the speed-up from 1 to 2 threads.
add_executable(tuning_throughput tuning_throughput.cpp)
target_link_libraries(tuning_throughput PRIVATE afc_examples)
afc_set_warnings(tuning_throughput)

# One derivative() of a plant written as equations (muparser bytecode) against the built-in model.
add_executable(equation_plant_bench equation_plant_bench.cpp)
target_link_libraries(equation_plant_bench PRIVATE afc_design benchmark::benchmark_main)
afc_set_warnings(equation_plant_bench)

# The floor any controller meets on seed 004's case 0 under |tau| <= u_M (open-loop optimal
# control by single shooting; docs/tuning-results.md).
add_executable(input_bound_floor input_bound_floor.cpp)
target_link_libraries(input_bound_floor PRIVATE afc_design ${NLOPT_LIBRARIES})
afc_set_warnings(input_bound_floor)
