# afc::runtime — the controller that runs on the target: header-only, C++17, Eigen only.
add_library(afc_runtime INTERFACE)
add_library(afc::runtime ALIAS afc_runtime)
target_include_directories(afc_runtime INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
set_target_properties(afc_runtime PROPERTIES EXPORT_NAME runtime)
target_link_libraries(afc_runtime INTERFACE Eigen3::Eigen)
target_compile_features(afc_runtime INTERFACE cxx_std_17)

# afc::runtime_io — loading and saving the frozen parameter file (adds nlohmann_json).
add_library(afc_runtime_io STATIC
  io/src/atomic_file.cpp
  io/src/frozen_file.cpp
  io/src/header_export.cpp io/src/fll_export.cpp
  io/src/json_field.cpp
  io/src/sha256.cpp)
add_library(afc::runtime_io ALIAS afc_runtime_io)
target_include_directories(afc_runtime_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/io/include> $<INSTALL_INTERFACE:include>)
set_target_properties(afc_runtime_io PROPERTIES EXPORT_NAME runtime_io)
target_link_libraries(afc_runtime_io PUBLIC afc_runtime nlohmann_json::nlohmann_json)
afc_set_warnings(afc_runtime_io)
