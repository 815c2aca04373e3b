#include "tools/common/number_format.h"

#include <cmath>
#include <cstdio>

namespace vigil {

std::string Num(double v, int significant) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", significant, std::abs(v) < 1e-12 ? 0.0 : v);
  return buf;
}

}  // namespace vigil
