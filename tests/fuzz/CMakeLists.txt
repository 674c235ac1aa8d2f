# libFuzzer targets (clang, AFC_BUILD_FUZZERS=ON; scripts/run-fuzz.sh builds and runs them).
function(afc_add_fuzzer name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

afc_add_fuzzer(frozen_file_fuzz frozen_file_fuzz.cpp afc_runtime_io)
afc_add_fuzzer(tune_config_fuzz tune_config_fuzz.cpp afc_cli)
afc_add_fuzzer(solve_problem_fuzz solve_problem_fuzz.cpp afc_cli)
