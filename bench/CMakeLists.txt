# Google Benchmark programs. Run e.g. `build/bench/runtime_bench`; results go to docs/performance.md.
add_executable(runtime_bench runtime_bench.cpp)
target_link_libraries(runtime_bench PRIVATE afc_design benchmark::benchmark_main)
afc_set_warnings(runtime_bench)
