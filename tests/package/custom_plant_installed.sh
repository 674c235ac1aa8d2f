#!/usr/bin/env bash
# Installs afc from BUILD_DIR into a scratch prefix, builds examples/custom_plant (a plant of the
# user's own, tuned through the C++ tuning API) against the installed package only, runs it, and
# checks that it exits 0, that the tuned cost is at most the starting cost and that the installed
# `afc verify` accepts the frozen file it wrote.
set -euo pipefail
build_dir=$1
source_dir=$2
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

cmake --install "$build_dir" --prefix "$scratch/prefix" > "$scratch/install.log"
echo "installed: $(du -sh "$scratch/prefix" | cut -f1) in $scratch/prefix"

# The example is compiled with afc's warning set, so that it stays clean for users who use one.
cmake -S "$source_dir/examples/custom_plant" -B "$scratch/build" -G Ninja \
      -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$scratch/prefix" \
      -DCMAKE_CXX_FLAGS="-Wall -Wextra -Wpedantic -Wshadow -Werror" > "$scratch/configure.log" ||
  { cat "$scratch/configure.log" >&2; exit 1; }
cmake --build "$scratch/build" > "$scratch/build.log" || { cat "$scratch/build.log" >&2; exit 1; }

"$scratch/build/custom_plant_tune" "$scratch/arm.afc.json" | tee "$scratch/run.log"
start=$(sed -n 's/^starting cost: //p' "$scratch/run.log")
tuned=$(sed -n 's/^tuned cost: //p' "$scratch/run.log")
if ! awk -v s="$start" -v t="$tuned" 'BEGIN { exit !(t != "" && t + 0 <= s + 0) }'; then
  echo "FAIL: tuned cost '$tuned' is not at most the starting cost '$start'" >&2
  exit 1
fi
"$scratch/prefix/bin/afc" verify "$scratch/arm.afc.json"
echo "ok: a user's plant tuned against the installed package; cost $start -> $tuned"
