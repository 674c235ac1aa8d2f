# A firmware-style program built against the *installed* afc package, the way a user embeds a
# frozen controller: either from a generated header (no parser, no file system on the target) or
# by loading the frozen file at start-up.
#
#   cmake -S examples/embed -B build-embed -DCMAKE_PREFIX_PATH=<afc prefix> \
#         -DAFC_CONTROLLER_HEADER=<afc export output>.hpp
#   cmake --build build-embed && build-embed/embed_from_header && build-embed/embed_from_file P.afc.json
cmake_minimum_required(VERSION 3.18)
project(afc_embed_example LANGUAGES CXX)

find_package(afc 0.1 REQUIRED COMPONENTS runtime runtime_io)

set(AFC_CONTROLLER_HEADER "" CACHE FILEPATH "header written by `afc export --format cpp-header`")

add_executable(embed_from_file from_file.cpp)
target_link_libraries(embed_from_file PRIVATE afc::runtime_io)
target_compile_features(embed_from_file PRIVATE cxx_std_17)

if(AFC_CONTROLLER_HEADER)
  add_executable(embed_from_header from_header.cpp)
  target_link_libraries(embed_from_header PRIVATE afc::runtime)  # header-only: Eigen and afc only
  target_compile_definitions(embed_from_header PRIVATE
                             AFC_CONTROLLER_HEADER="${AFC_CONTROLLER_HEADER}")
  target_compile_features(embed_from_header PRIVATE cxx_std_17)
endif()
