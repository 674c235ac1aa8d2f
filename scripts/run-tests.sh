#!/usr/bin/env bash
# The test command of README.md: installs what is missing, builds everything, runs every ctest.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh"
export OPENBLAS_NUM_THREADS=1
ctest --test-dir "${AFC_BUILD_DIR:-$root/build}" --output-on-failure -j "$(nproc)" "$@"
