#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (AddressSanitizer + UndefinedBehaviorSanitizer + leak
# checking) into ./build-fuzz and runs each for a bounded smoke run from the committed seed
# corpus (tests/fuzz/corpus/<target>, copied to a scratch directory so the repository stays
# unchanged). Exits non-zero on any crash, sanitizer report, leak or timeout.
#   AFC_FUZZ_RUNS   executions per target (default 100000)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
runs=${AFC_FUZZ_RUNS:-100000}
source scripts/sanitized-build.sh
cmake --build build-fuzz --target frozen_file_fuzz tune_config_fuzz solve_problem_fuzz
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
for target in frozen_file_fuzz tune_config_fuzz solve_problem_fuzz; do
  corpus="tests/fuzz/corpus/${target%_fuzz}"
  mkdir -p "$scratch/$target"
  cp "$corpus"/* "$scratch/$target/"
  start=$(date +%s)
  ./build-fuzz/tests/fuzz/$target "$scratch/$target" -runs="$runs" -max_len=8192 -timeout=10 \
      -rss_limit_mb=2048 -print_final_stats=1 > "$scratch/$target.log" 2>&1 || {
    tail -60 "$scratch/$target.log"
    echo "fuzz: $target FAILED (see the report above)" >&2
    exit 1
  }
  executed=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$scratch/$target.log" | grep -o '[0-9]*$')
  echo "fuzz: $target: ${executed:-?} executions in $(( $(date +%s) - start )) s, no crash, leak or sanitizer report"
done
