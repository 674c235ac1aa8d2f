#!/usr/bin/env bash
# The whole ctest suite built with clang and AddressSanitizer + UndefinedBehaviorSanitizer (leak
# checking on) in ./build-fuzz, the same instrumented build the fuzzers use (scripts/run-fuzz.sh),
# so the libraries are compiled once for both. Any sanitizer report fails the test it occurs in.
#   - embed_installed_package and custom_plant_installed are left out: they install the
#     (instrumented) libraries and link an uninstrumented program against them, which cannot work;
#     the plain build runs them.
#   - the soak runs 10^6 steps per scheme here (AFC_SOAK_STEPS), 10^7 in the plain build.
#   - the allocation-counting tests skip themselves (the sanitizer owns malloc).
#   - the heaviest simulation sweeps are left out (they run in the plain build; here each would
#     take minutes for code paths the other tests already cover): every corner of each tuning
#     target's box, the seed-003 target with its 375-weight fuzzy-neural part, the long seed-003
#     boundedness run, the seed-000 generic-versus-tuner cost comparison, and the README's
#     default tune run through the binary (218 s of the 645 s sanitized ctest on the
#     2-core machine, the longest test; the shorter tune and replay tests cover its code).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
source scripts/sanitized-build.sh
cmake --build build-fuzz
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export AFC_SOAK_STEPS=${AFC_SOAK_STEPS:-1000000}
export OPENBLAS_NUM_THREADS=1
start=$(date +%s)
heavy='EveryCornerOfTheBox|seed003_gyroscope|SeedTargets003\.PaperValues|FuzzyNeuralPartStaysBounded'
heavy+='|GenericCostEqualsTheSeed000TunersCost|TuneReplay\.DefaultExampleThroughTheBinaryAsReadmeRunsIt'
installed='^embed_installed_package$|^custom_plant_installed$'
ctest --test-dir build-fuzz --output-on-failure -j "$(nproc)" -E "$installed|$heavy" "$@"
echo "sanitizers: the ctest suite under ASan + UBSan passed in $(( $(date +%s) - start )) s"
