#pragma once
/// \file
/// The one error type for bad input files: which file, which field, what was expected.
/// `vigil` prints it as `FILE: FIELD: expected ...` and exits with code 2.

#include <stdexcept>
#include <string>

#include "core/common/field_error.h"

namespace vigil::io {

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string field, std::string message)
      : std::runtime_error(Format(file, field, message)),
        file_(std::move(file)),
        field_(std::move(field)),
        detail_(std::move(message)) {}
  /// From a core Validate() result.
  InputError(std::string file, const FieldError& e)
      : InputError(std::move(file), e.field,
                   "expected " + e.expected + (e.got.empty() ? "" : ", got " + e.got)) {}

  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  const std::string& detail() const { return detail_; }

 private:
  static std::string Format(const std::string& file, const std::string& field,
                            const std::string& message) {
    std::string s = file;
    if (!field.empty()) s += ": " + field;
    return s + ": " + message;
  }
  std::string file_, field_, detail_;
};

}  // namespace vigil::io
