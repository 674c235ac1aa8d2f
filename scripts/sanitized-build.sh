# Sourced by run-sanitizers.sh and run-fuzz.sh: configures ./build-fuzz, the clang build with
# AddressSanitizer + UndefinedBehaviorSanitizer (and libFuzzer coverage) over every library, the
# tests and the fuzz targets. One configuration for both scripts, so neither rebuilds the other's
# objects. -O1 with line tables only (not full debug info): sanitizer reports keep file:line stack
# traces, and the cold instrumented build is ~40 % faster with 4x smaller objects (measured on
# design/src/riccati.cpp: 159 s -> 98 s, 16 MB -> 4 MB, on the shared 2-core machine).
# AFC_UNITY_BUILD=1 (set by scripts/run-tests.sh) compiles the test suites in unity batches.
launcher=()
command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
unity=OFF
[[ "${AFC_UNITY_BUILD:-0}" == 1 ]] && unity=ON
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO='-O1 -gline-tables-only -DNDEBUG' \
      -DAFC_BUILD_FUZZERS=ON -DAFC_BUILD_TESTS=ON -DAFC_BUILD_BENCH=OFF -DAFC_UNITY_BUILD=$unity \
      "${launcher[@]}" > /dev/null
