#!/usr/bin/env bash
# The runtime tests under valgrind memcheck (the plain Release build in ./build, so the code is the
# shipped code, not an instrumented one). Fails on any memcheck error or definite leak.
# --soname-synonyms=somalloc=NONE lets valgrind replace the test binary's own malloc hook
# (tests/runtime/allocation_counter.cpp) as well, so every block is tracked; the allocation
# counters then see nothing, so the three allocation tests are left out here (the plain ctest run
# asserts them).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${AFC_BUILD_DIR:-$root/build}"
export OPENBLAS_NUM_THREADS=1
start=$(date +%s)
cd "$root"
valgrind --tool=memcheck --error-exitcode=99 --leak-check=full --show-leak-kinds=definite \
         --errors-for-leak-kinds=definite --soname-synonyms=somalloc=NONE --quiet \
         "$build/tests/runtime_tests" --gtest_brief=1 \
         --gtest_filter='-*StepDoesNotAllocate*' "$@"
echo "valgrind: runtime_tests clean under memcheck in $(( $(date +%s) - start )) s"
