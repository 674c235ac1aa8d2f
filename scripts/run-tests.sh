#!/usr/bin/env bash
# The test command of README.md: installs what is missing, builds everything, runs every ctest,
# then the fuzzers' bounded smoke run (scripts/run-fuzz.sh, a separate clang build).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh"
export OPENBLAS_NUM_THREADS=1
ctest --test-dir "${AFC_BUILD_DIR:-$root/build}" --output-on-failure -j "$(nproc)" "$@"
[[ "${AFC_SKIP_FUZZ:-0}" == 1 ]] || bash "$root/scripts/run-fuzz.sh"
