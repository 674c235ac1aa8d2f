// The one error type for bad user input (configs, frozen files, problem files).
#pragma once

#include <stdexcept>
#include <string>

namespace afc::io {

/// Bad input. what() is "FILE: FIELD: reason", the form every afc command prints after "error: ".
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string field, std::string reason)
      : std::runtime_error(file + ": " + (field.empty() ? std::string() : field + ": ") + reason),
        file_(std::move(file)),
        field_(std::move(field)),
        reason_(std::move(reason)) {}

  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_;
  std::string field_;
  std::string reason_;
};

}  // namespace afc::io
