# Tuning afc's controller for a plant of your own, built against the *installed* afc package:
#
#   cmake -S examples/custom_plant -B build-custom -DCMAKE_PREFIX_PATH=<afc prefix>
#   cmake --build build-custom && build-custom/custom_plant_tune out.afc.json
cmake_minimum_required(VERSION 3.18)
project(afc_custom_plant_example LANGUAGES CXX)

# tuning pulls in design, lmi, runtime_io and runtime (and the optimisers they link).
find_package(afc 0.1 REQUIRED COMPONENTS tuning)

add_executable(custom_plant_tune main.cpp)
target_link_libraries(custom_plant_tune PRIVATE afc::tuning)
target_compile_features(custom_plant_tune PRIVATE cxx_std_17)
