// YAML configs are read as JSON trees, so that configs and frozen files share one strict reader.
// The places of the nodes are kept beside the tree, so that an error about a field can say on
// which line and column of the file the field is written.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "afc/io/input_error.hpp"

namespace afc::cli {

/// A place in a text file, 1-based.
struct TextLocation {
  int line = 0;
  int column = 0;
};

/// Where each node of one YAML document is written, by field path in the spelling of
/// io::JsonField's messages (keys joined by '.', list elements as "[i]", "" for the document).
/// A mapping member is placed at its key, a list element at the element itself.
class YamlLocations {
 public:
  YamlLocations() = default;
  explicit YamlLocations(std::string source) : source_(std::move(source)) {}

  void record(const std::string& field, TextLocation where) { places_[field] = where; }
  /// The place of `field`, or of its deepest recorded prefix ("a.b[2].c", "a.b[2]", "a.b", "a",
  /// ""): a missing key is placed at the mapping it is missing from.
  std::optional<TextLocation> find(const std::string& field) const;
  /// `error` with the place of its field, when it is about this document's file and has no place
  /// yet; otherwise `error` unchanged.
  io::InputError locate(const io::InputError& error) const;

 private:
  std::string source_;
  std::map<std::string, TextLocation> places_;
};

struct YamlDocument {
  nlohmann::json tree;
  YamlLocations locations;

  /// Runs `read` (which reads `tree`) and rethrows each io::InputError it throws with the place of
  /// the field at fault.
  template <class Read>
  auto read_located(Read&& read) const -> decltype(read()) {
    try {
      return read();
    } catch (const io::InputError& e) {
      throw locations.locate(e);
    }
  }
};

/// Parses the YAML text (`source` names it in messages). Plain scalars become numbers, booleans
/// or null when they read as such (YAML 1.2 core schema), quoted scalars stay strings. Throws
/// io::InputError naming the file, with the line and column for syntax errors and duplicate keys.
YamlDocument parse_yaml_document(const std::string& text, const std::string& source);
YamlDocument load_yaml_document(const std::string& path);

/// The tree alone (no places).
nlohmann::json load_yaml_as_json(const std::string& path);
nlohmann::json parse_yaml_as_json(const std::string& text, const std::string& source);

}  // namespace afc::cli
