#!/usr/bin/env bash
# Configures and builds afc in ./build (Release, Ninja, warnings as errors). Extra arguments are
# CMake build targets; with none, everything is built. AFC_UNITY_BUILD=1 compiles the test suites
# in unity batches (what CI does, scripts/run-tests.sh; off by default, see docs/reliability.md).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${AFC_BUILD_DIR:-$root/build}"
jobs="${AFC_JOBS:-$(nproc)}"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
unity=OFF
[[ "${AFC_UNITY_BUILD:-0}" == 1 ]] && unity=ON
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DAFC_WARNINGS_AS_ERRORS=ON \
      -DAFC_UNITY_BUILD=$unity "${launcher[@]}" >/dev/null
targets=()
for t in "$@"; do targets+=(--target "$t"); done
cmake --build "$build" -j "$jobs" "${targets[@]}"
