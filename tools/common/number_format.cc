#include "tools/common/number_format.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace vigil {

std::string Num(double v, int significant) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", significant, std::abs(v) < 1e-12 ? 0.0 : v);
  return buf;
}

std::string ExactNum(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  if (std::strtod(buf, nullptr) != v) std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace vigil
