#!/usr/bin/env bash
# The main job of README.md on its built-in default: autotune the seed-000 inverted pendulum
# (examples/seed000_pendulum/tune.yaml) and write the frozen file, trace, summary, figures and
# the HTML report to ./out.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh" afc
export OPENBLAS_NUM_THREADS=1
"${AFC_BUILD_DIR:-$root/build}/cli/afc" tune "$root/examples/seed000_pendulum/tune.yaml" --out "${1:-$root/out}" --report
