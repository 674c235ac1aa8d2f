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
