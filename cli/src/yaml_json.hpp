// YAML configs are read as JSON trees, so that configs and frozen files share one strict reader.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace afc::cli {

/// Parses the YAML file at `path`. Plain scalars become numbers, booleans or null when they read
/// as such (YAML 1.2 core schema), quoted scalars stay strings. Throws io::InputError naming the
/// file (and line and column for syntax errors).
nlohmann::json load_yaml_as_json(const std::string& path);
nlohmann::json parse_yaml_as_json(const std::string& text, const std::string& source);

}  // namespace afc::cli
