#pragma once
/// \file
/// Exact integral of 1/r along a straight segment travelled at constant speed, with its partial
/// derivatives: the building block of the marsupial transcription (seed §5.2).
///
/// Both the information rate (5.74) and the signal returned to the opponent's sensor (5.77)-(5.78)
/// of an agent are constants times 1/r(t), r = distance to the object at the origin (5.72)-(5.73).
/// Along a segment q(t) = P + v e(u) t, 0 <= t <= h, the integral has a closed form. A path that
/// passes close to the origin makes any fixed-step quadrature wrong (the integrand peaks like
/// 1/distance), so the transcription integrates every segment exactly. The formulas are written
/// in the segment's own frame (along-track s, signed cross-track n) in forms that stay accurate
/// for radial motion (n = 0), which is exactly where the optimal paths lie (Theorem 5.2.3).

#include "core/common/geometry.h"

namespace vigil::marsupial {

/// E = integral_0^h dt / |P + v e(u) t| with e(u) = (cos u, sin u), and its partial derivatives.
/// `value` is +infinity when the segment passes through the origin (or starts or ends on it);
/// the derivatives are then zero.
struct SegmentIntegral {
  double value = 0.0;
  Point2 d_start = Point2::Zero();  ///< dE/dP
  double d_heading = 0.0;           ///< dE/du
  double d_duration = 0.0;          ///< dE/dh (= 1/r at the end)
};

/// Exact E for a segment from `start` with heading `heading`, speed `speed` > 0 and duration
/// `duration` >= 0.
SegmentIntegral InverseDistanceIntegral(const Point2& start, double heading, double speed,
                                        double duration);

/// integral_0^h q(t) / |q(t)|^3 dt along the same segment (= -dE/dP): the closed-form moment the
/// costate equations (5.83)-(5.86) integrate.
inline Point2 InverseCubeMoment(const Point2& start, double heading, double speed,
                                double duration) {
  return -InverseDistanceIntegral(start, heading, speed, duration).d_start;
}

}  // namespace vigil::marsupial
