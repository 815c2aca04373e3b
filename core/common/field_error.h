#pragma once
/// \file
/// The answer of every `Validate()` in the core: which field is wrong and what was expected.
///
/// Field paths use the names of the scenario file, e.g. `stationary[2].deadline`, so that the
/// services layer can report "file, field, expected" without translating names.

#include <charconv>
#include <optional>
#include <sstream>
#include <string>

namespace vigil {

struct FieldError {
  std::string field;     ///< Path of the offending field, in scenario-file names.
  std::string expected;  ///< What a valid value looks like ("a number > 0").
  std::string got;       ///< What was found, printed (may be empty).

  std::string ToString() const {
    std::ostringstream s;
    s << field << ": expected " << expected;
    if (!got.empty()) s << ", got " << got;
    return s.str();
  }
};

/// Result of a validation: empty when the input is valid.
using Validation = std::optional<FieldError>;

/// Builds a field path such as `stationary[3].deadline`.
inline std::string FieldPath(const std::string& list, std::size_t index,
                             const std::string& member) {
  return list + "[" + std::to_string(index) + "]" + (member.empty() ? "" : "." + member);
}

/// Prints a number the way people write it: the shortest form that reads back as the same
/// double (`19.8`, not `19.800000000000001`; `30`, `1e-12`, `inf`, `nan`).
inline std::string PrintNumber(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace vigil
