#!/usr/bin/env bash
# The test command of README.md: installs what is missing, builds everything, runs every ctest,
# then valgrind on the runtime tests, the suite under sanitizers and the fuzzers' bounded smoke
# run (scripts/run-fuzz.sh; the last two share a separate clang build).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/setup.sh"
# Both cold builds (plain and sanitized) compile the test suites in unity batches: about 35 % less
# compile time for them (docs/reliability.md, "Build time"). AFC_UNITY_BUILD=0 turns it off.
export AFC_UNITY_BUILD=${AFC_UNITY_BUILD:-1}
bash "$root/scripts/build.sh"
export OPENBLAS_NUM_THREADS=1
ctest --test-dir "${AFC_BUILD_DIR:-$root/build}" --output-on-failure -j "$(nproc)" "$@"
# Memory checking: the runtime tests under valgrind, the whole suite under ASan + UBSan (clang,
# ./build-fuzz), then the fuzzers' smoke run on that same instrumented build.
[[ "${AFC_SKIP_VALGRIND:-0}" == 1 ]] || bash "$root/scripts/run-valgrind.sh"
[[ "${AFC_SKIP_SANITIZERS:-0}" == 1 ]] || bash "$root/scripts/run-sanitizers.sh"
[[ "${AFC_SKIP_FUZZ:-0}" == 1 ]] || bash "$root/scripts/run-fuzz.sh"
