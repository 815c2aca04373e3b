#pragma once
/// \file
/// Preconditions of the core that survive release builds. `assert` vanishes under NDEBUG (the
/// RelWithDebInfo build defines it), so a caller that breaks a precondition would read out of
/// bounds in exactly the builds that run missions. VIGIL_CHECK throws std::invalid_argument
/// naming the condition and the place instead; it is for programming errors of a caller (a
/// query whose sizes disagree), not for bad input, which Validate() reports as a FieldError.

#include <stdexcept>
#include <string>

namespace vigil::detail {

[[noreturn]] inline void CheckFailed(const char* condition, const char* file, int line) {
  throw std::invalid_argument(std::string(file) + ":" + std::to_string(line) +
                              ": precondition failed: " + condition);
}

}  // namespace vigil::detail

/// Throws std::invalid_argument when `condition` is false, in every build type.
#define VIGIL_CHECK(condition)        \
  ((condition) ? static_cast<void>(0) \
               : ::vigil::detail::CheckFailed(#condition, __FILE__, __LINE__))
