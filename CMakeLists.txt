cmake_minimum_required(VERSION 3.18)
project(afc VERSION 0.1.0 DESCRIPTION "Adaptive fuzzy(-neural) controllers: design, tune, freeze, run"
        LANGUAGES CXX)

option(AFC_WARNINGS_AS_ERRORS "Treat compiler warnings as errors (CI sets this)" OFF)
option(AFC_BUILD_TESTS "Build the GoogleTest suites" ON)
option(AFC_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(AFC_BUILD_FUZZERS "Build the libFuzzer targets (clang; scripts/run-fuzz.sh)" OFF)
option(AFC_UNITY_BUILD "Compile the test suites in batches of AFC_UNITY_BATCH_SIZE sources" OFF)
set(AFC_UNITY_BATCH_SIZE 4 CACHE STRING "Sources per unity batch (AFC_UNITY_BUILD)")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(AfcWarnings)
include(AfcUnityBuild)
include(AfcDependencies)
if(AFC_BUILD_FUZZERS)
  # Every library is built instrumented for coverage and with AddressSanitizer and
  # UndefinedBehaviorSanitizer, so that a fuzzer finds memory and UB errors anywhere below it.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Layers, in dependency order: runtime <- lmi <- design <- tuning <- cli (see ../shared/DESIGN.md).
add_subdirectory(runtime)
add_subdirectory(lmi)
add_subdirectory(design)
add_subdirectory(tuning)
add_subdirectory(examples)
add_subdirectory(cli)
include(AfcInstall)

if(AFC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(AFC_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(AFC_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
