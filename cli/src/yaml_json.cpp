#include "yaml_json.hpp"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cstdlib>
#include <limits>
#include <regex>

#include "afc/io/atomic_file.hpp"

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

// yaml-cpp marks are 0-based, and -1 when unknown (then line 0: "no place").
TextLocation location_of(const YAML::Mark& mark) {
  if (mark.line < 0 || mark.column < 0)
    return {};
  return {mark.line + 1, mark.column + 1};
}

class Converter {
 public:
  Converter(const std::string& source, YamlLocations& locations)
      : source_(source), locations_(locations) {}

  // `path` is the node's field path; the caller has recorded the node's own place.
  nlohmann::json convert(const YAML::Node& node, const std::string& path) {
    switch (node.Type()) {
      case YAML::NodeType::Null:
      case YAML::NodeType::Undefined:
        return nullptr;
      case YAML::NodeType::Scalar:
        return scalar_to_json(node);
      case YAML::NodeType::Sequence: {
        nlohmann::json a = nlohmann::json::array();
        std::size_t index = 0;
        for (const auto& item : node) {
          const std::string child = path + "[" + std::to_string(index++) + "]";
          place(child, item.Mark());
          a.push_back(convert(item, child));
        }
        return a;
      }
      case YAML::NodeType::Map: {
        nlohmann::json o = nlohmann::json::object();
        for (const auto& kv : node) {
          const std::string key = kv.first.as<std::string>();
          const std::string child = path.empty() ? key : path + "." + key;
          const TextLocation where = location_of(kv.first.Mark());
          if (o.contains(key)) {
            const auto first = locations_.find(child);
            throw io::InputError(source_, where.line, where.column, child,
                                 "duplicate key (first given on line " +
                                     std::to_string(first ? first->line : 0) + ")");
          }
          locations_.record(child, where);
          o[key] = convert(kv.second, child);
        }
        return o;
      }
    }
    return nullptr;
  }

  void place(const std::string& path, const YAML::Mark& mark) {
    const TextLocation where = location_of(mark);
    if (where.line > 0)
      locations_.record(path, where);
  }

 private:
  const std::string& source_;
  YamlLocations& locations_;
};

// The field path one level up: "a.b[2].c" -> "a.b[2]" -> "a.b" -> "a" -> "".
std::string parent_path(const std::string& field) {
  const auto cut = field.find_last_of(".[");
  return cut == std::string::npos ? std::string() : field.substr(0, cut);
}

}  // namespace

std::optional<TextLocation> YamlLocations::find(const std::string& field) const {
  std::string path = field;
  while (true) {
    const auto it = places_.find(path);
    if (it != places_.end())
      return it->second;
    if (path.empty())
      return std::nullopt;
    path = parent_path(path);
  }
}

io::InputError YamlLocations::locate(const io::InputError& error) const {
  if (error.file() != source_ || error.line() > 0)
    return error;
  const auto where = find(error.field());
  if (!where)
    return error;
  return io::InputError(error.file(), where->line, where->column, error.field(), error.reason());
}

YamlDocument parse_yaml_document(const std::string& text, const std::string& source) {
  YamlDocument document;
  document.locations = YamlLocations(source);
  try {
    const YAML::Node root = YAML::Load(text);
    Converter converter(source, document.locations);
    converter.place("", root.Mark());
    document.tree = converter.convert(root, "");
  } catch (const YAML::Exception& e) {
    const TextLocation where = location_of(e.mark);
    throw io::InputError(source, where.line, where.column, "", e.msg);
  }
  return document;
}

YamlDocument load_yaml_document(const std::string& path) {
  return parse_yaml_document(io::read_file(path), path);
}

nlohmann::json parse_yaml_as_json(const std::string& text, const std::string& source) {
  return parse_yaml_document(text, source).tree;
}

nlohmann::json load_yaml_as_json(const std::string& path) {
  return load_yaml_document(path).tree;
}

}  // namespace afc::cli
