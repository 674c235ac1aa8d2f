#!/usr/bin/env bash
# Installs afc from BUILD_DIR into a scratch prefix, freezes and exports a controller, builds
# examples/embed against the installed package only, and checks that the header-built and the
# file-loaded programs print the same line; also compiles one program with pkg-config flags.
set -euo pipefail
build_dir=$1
source_dir=$2
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

cmake --install "$build_dir" --prefix "$scratch/prefix" > "$scratch/install.log"
afc="$scratch/prefix/bin/afc"
test -x "$afc"

# Relocatable: the exported targets name their third-party libraries by imported target
# (LAPACK::LAPACK, PkgConfig::MUPARSER, ...), which afcConfig.cmake finds on the consumer's
# machine, never by a path of this one.
by_path=$(find "$scratch/prefix" -name 'afc*Targets*.cmake' -exec grep -h 'INTERFACE_LINK_LIBRARIES' {} + |
          grep '/' || true)
if [[ -n "$by_path" ]]; then
  echo "FAIL: the installed targets link libraries by absolute path:" >&2
  echo "$by_path" >&2
  exit 1
fi
"$afc" tune "$source_dir/tests/data/quick_tune.yaml" --out "$scratch/tuned" > /dev/null
"$afc" export "$scratch/tuned/params.afc.json" --format cpp-header --out "$scratch/controller.hpp"

cmake -S "$source_dir/examples/embed" -B "$scratch/embed" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$scratch/prefix" -DAFC_CONTROLLER_HEADER="$scratch/controller.hpp" \
      > "$scratch/configure.log"
cmake --build "$scratch/embed" > "$scratch/build.log"
from_header=$("$scratch/embed/embed_from_header")
from_file=$("$scratch/embed/embed_from_file" "$scratch/tuned/params.afc.json")
echo "header: $from_header"
echo "file:   $from_file"
if [[ "$from_header" != "$from_file" ]]; then
  echo "FAIL: the header-built and file-loaded controllers differ" >&2
  exit 1
fi

# pkg-config: the header-only runtime with nothing but the .pc file's flags.
export PKG_CONFIG_PATH="$scratch/prefix/share/pkgconfig"
flags=$(pkg-config --cflags afc-runtime)
"${CXX:-c++}" -std=c++17 -O2 $flags -I"$source_dir/examples/embed" \
  -DAFC_CONTROLLER_HEADER="\"$scratch/controller.hpp\"" \
  "$source_dir/examples/embed/from_header.cpp" -o "$scratch/pkgconfig_build"
from_pkgconfig=$("$scratch/pkgconfig_build")
if [[ "$from_pkgconfig" != "$from_header" ]]; then
  echo "FAIL: the pkg-config build differs" >&2
  exit 1
fi
echo "ok: installed package, CMake and pkg-config builds agree"
