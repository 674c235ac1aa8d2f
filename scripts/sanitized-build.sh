# Sourced by run-sanitizers.sh and run-fuzz.sh: configures ./build-fuzz, the clang build with
# AddressSanitizer + UndefinedBehaviorSanitizer (and libFuzzer coverage) over every library, the
# tests and the fuzz targets. One configuration for both scripts, so neither rebuilds the other's
# objects.
launcher=()
command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
      -DAFC_BUILD_FUZZERS=ON -DAFC_BUILD_TESTS=ON -DAFC_BUILD_BENCH=OFF "${launcher[@]}" > /dev/null
