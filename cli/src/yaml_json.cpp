#include "yaml_json.hpp"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cstdlib>
#include <limits>
#include <regex>

#include "afc/io/atomic_file.hpp"
#include "afc/io/input_error.hpp"

namespace afc::cli {
namespace {

nlohmann::json scalar_to_json(const YAML::Node& node) {
  const std::string& text = node.Scalar();
  if (node.Tag() == "!")
    return text;  // quoted: always a string
  static const std::regex kInteger(R"([-+]?[0-9]+)");
  static const std::regex kFloat(R"([-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?)");
  if (text.empty() || text == "~" || text == "null" || text == "Null" || text == "NULL")
    return nullptr;
  if (text == "true" || text == "True" || text == "TRUE")
    return true;
  if (text == "false" || text == "False" || text == "FALSE")
    return false;
  if (std::regex_match(text, kInteger)) {
    errno = 0;
    const long long v = std::strtoll(text.c_str(), nullptr, 10);
    if (errno == 0)
      return v;
  }
  if (std::regex_match(text, kFloat))
    return std::strtod(text.c_str(), nullptr);
  if (text == ".inf" || text == "+.inf" || text == ".Inf")
    return std::numeric_limits<double>::infinity();
  if (text == "-.inf" || text == "-.Inf")
    return -std::numeric_limits<double>::infinity();
  if (text == ".nan" || text == ".NaN" || text == ".NAN")
    return std::numeric_limits<double>::quiet_NaN();
  return text;
}

nlohmann::json to_json(const YAML::Node& node, const std::string& source) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      return nullptr;
    case YAML::NodeType::Scalar:
      return scalar_to_json(node);
    case YAML::NodeType::Sequence: {
      nlohmann::json a = nlohmann::json::array();
      for (const auto& item : node)
        a.push_back(to_json(item, source));
      return a;
    }
    case YAML::NodeType::Map: {
      nlohmann::json o = nlohmann::json::object();
      for (const auto& kv : node) {
        const std::string key = kv.first.as<std::string>();
        if (o.contains(key)) {
          throw io::InputError(
              source, key, "duplicate key (line " + std::to_string(kv.first.Mark().line + 1) + ")");
        }
        o[key] = to_json(kv.second, source);
      }
      return o;
    }
  }
  return nullptr;
}

}  // namespace

nlohmann::json parse_yaml_as_json(const std::string& text, const std::string& source) {
  try {
    return to_json(YAML::Load(text), source);
  } catch (const YAML::Exception& e) {
    throw io::InputError(source, "",
                         "line " + std::to_string(e.mark.line + 1) + ", column " +
                             std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
}

nlohmann::json load_yaml_as_json(const std::string& path) {
  return parse_yaml_as_json(io::read_file(path), path);
}

}  // namespace afc::cli
