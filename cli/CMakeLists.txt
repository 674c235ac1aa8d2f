# The `afc` command: a thin front end over the layers (YAML in, files and reports out).
add_library(afc_cli STATIC src/commands.cpp src/config.cpp src/csv_export.cpp src/design_command.cpp src/example_tune_command.cpp src/list_command.cpp src/plant_config.cpp src/plots.cpp src/reproduce_command.cpp src/report_command.cpp src/scenario_cases.cpp
            src/scheme_config.cpp src/scheme_defaults.cpp
            src/report.cpp src/report_figures.cpp src/solve_command.cpp src/yaml_json.cpp)
target_include_directories(afc_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(afc_cli PUBLIC afc_tuning afc_examples PRIVATE yaml-cpp)
target_compile_definitions(afc_cli PRIVATE AFC_VERSION="${PROJECT_VERSION}")
afc_set_warnings(afc_cli)

add_executable(afc src/main.cpp)
target_link_libraries(afc PRIVATE afc_cli CLI11::CLI11)
afc_set_warnings(afc)
