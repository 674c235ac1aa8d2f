// The one error type for bad user input (configs, frozen files, problem files).
#pragma once

#include <stdexcept>
#include <string>

namespace afc::io {

/// Bad input. what() is "FILE: FIELD: reason", or "FILE:LINE:COLUMN: FIELD: reason" when the
/// place in the file is known (YAML configs), the form every afc command prints after "error: ".
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string field, std::string reason)
      : InputError(std::move(file), 0, 0, std::move(field), std::move(reason)) {}
  /// `line` and `column` are 1-based; 0 means unknown (and is not printed).
  InputError(std::string file, int line, int column, std::string field, std::string reason)
      : std::runtime_error(message(file, line, column, field, reason)),
        file_(std::move(file)),
        field_(std::move(field)),
        reason_(std::move(reason)),
        line_(line),
        column_(column) {}

  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  const std::string& reason() const { return reason_; }
  int line() const { return line_; }      ///< 1-based, 0 when unknown
  int column() const { return column_; }  ///< 1-based, 0 when unknown

 private:
  static std::string message(const std::string& file, int line, int column,
                             const std::string& field, const std::string& reason) {
    std::string place = file;
    if (line > 0) {
      place += ":" + std::to_string(line);
      if (column > 0)
        place += ":" + std::to_string(column);
    }
    return place + ": " + (field.empty() ? std::string() : field + ": ") + reason;
  }

  std::string file_;
  std::string field_;
  std::string reason_;
  int line_ = 0;
  int column_ = 0;
};

}  // namespace afc::io
