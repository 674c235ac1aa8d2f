// Strict, path-tracking reading of JSON trees (frozen files, and YAML configs converted to JSON).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "afc/io/input_error.hpp"

namespace afc::io {

/// A JSON value together with where it came from (file and dotted field path), so that every
/// error names the file, the field and the reason. The referenced tree must outlive the field.
class JsonField {
 public:
  JsonField(const nlohmann::json& node, std::string file, std::string path = "")
      : node_(&node), file_(std::move(file)), path_(std::move(path)) {}

  const nlohmann::json& json() const { return *node_; }
  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }

  /// Throws InputError("FILE", "PATH", reason).
  [[noreturn]] void fail(const std::string& reason) const;

  bool has(const std::string& key) const;
  /// The member `key` of this object; fails with "missing" when absent or null (NaN and infinity
  /// are written as null, so the message says so).
  JsonField at(const std::string& key) const;
  /// The member `key`, or nothing when it is absent or null.
  std::optional<JsonField> find(const std::string& key) const;
  /// Fails naming the first member that is not in `allowed` (catches typos in keys).
  void require_only(std::initializer_list<const char*> allowed) const;

  std::size_t size() const;  ///< elements of an array (fails if not an array)
  JsonField element(std::size_t index) const;

  double number() const;  ///< a finite number
  double number_at_least(double lower) const;
  double positive() const;  ///< a finite number > 0
  long integer() const;
  bool boolean() const;
  std::string string() const;
  /// A string that must be one of `choices`; returns its index.
  std::size_t choice(std::initializer_list<const char*> choices) const;
  std::vector<double> numbers() const;  ///< an array of finite numbers
  std::vector<long> integers() const;   ///< an array of integers
  Eigen::VectorXd vector(std::ptrdiff_t expected_size = -1) const;
  /// An array of rows of equal length (expected sizes checked when >= 0).
  Eigen::MatrixXd matrix(std::ptrdiff_t rows = -1, std::ptrdiff_t cols = -1) const;

 private:
  std::string child_path(const std::string& key) const;
  std::string type_name() const;

  const nlohmann::json* node_;
  std::string file_;
  std::string path_;
};

/// JSON for an Eigen vector / matrix (array / array of rows).
nlohmann::json to_json_array(const Eigen::VectorXd& v);
nlohmann::json to_json_rows(const Eigen::MatrixXd& m);

}  // namespace afc::io
