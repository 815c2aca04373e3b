#include "core/marsupial/segment_integral.h"

#include <cmath>
#include <limits>

namespace vigil::marsupial {

SegmentIntegral InverseDistanceIntegral(const Point2& start, double heading, double speed,
                                        double duration) {
  SegmentIntegral out;
  const Point2 e(std::cos(heading), std::sin(heading));
  const double v = speed, h = duration;
  const double s0 = start.dot(e);                          // along-track coordinate at t = 0
  const double n = start.x() * e.y() - start.y() * e.x();  // signed cross-track distance
  const double s1 = s0 + v * h;
  const double r0 = std::hypot(s0, n), r1 = std::hypot(s1, n);
  const double inf = std::numeric_limits<double>::infinity();
  if (r0 == 0.0 || r1 == 0.0) {
    out.value = inf;
    return out;
  }
  out.d_duration = 1.0 / r1;
  if (h == 0.0) return out;

  // E = (A(s1) - A(s0)) / v with A(s) = ln(s + sqrt(s^2 + n^2)); evaluated as log1p of a
  // cancellation-free ratio on each side of the closest approach.
  const double sum_s = s0 + s1, sum_r = r0 + r1;
  double d_n;  // dE/dn
  if (s0 >= 0.0) {
    out.value = std::log1p(v * h * (1.0 + sum_s / sum_r) / (s0 + r0)) / v;
  } else if (s1 <= 0.0) {
    out.value = std::log1p(v * h * (1.0 - sum_s / sum_r) / (r1 - s1)) / v;
  } else {
    // Crosses the closest approach: both terms positive, no cancellation.
    if (n == 0.0) {
      out.value = inf;
      out.d_duration = 0.0;
      return out;
    }
    out.value = (std::log(s1 + r1) + std::log(r0 - s0) - 2.0 * std::log(std::fabs(n))) / v;
  }
  if (s0 >= 0.0 || s1 <= 0.0) {
    // s0/r0 - s1/r1 = -n^2 (s1^2 - s0^2) / ((s1 r0 + s0 r1) r0 r1) when s0, s1 share a sign.
    d_n = -n * h * sum_s / ((s1 * r0 + s0 * r1) * r0 * r1);
  } else {
    d_n = (s0 / r0 - s1 / r1) / (v * n);
  }
  // 1/r1 - 1/r0 = -(s1 - s0)(s1 + s0) / ((r0 + r1) r0 r1).
  const double d_s0 = -h * sum_s / (sum_r * r0 * r1);
  // Chain rule: ds0/dP = e, dn/dP = (e_y, -e_x), ds0/du = -n, dn/du = s0.
  out.d_start = d_s0 * e + d_n * Point2(e.y(), -e.x());
  out.d_heading = -d_s0 * n + d_n * s0;
  return out;
}

}  // namespace vigil::marsupial
