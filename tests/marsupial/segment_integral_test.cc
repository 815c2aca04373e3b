// Exact segment integrals of 1/r (core/marsupial/segment_integral.h) against fine quadrature and
// their derivatives against finite differences, including segments that pass close to the origin.
#include "core/marsupial/segment_integral.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/common/rng.h"

namespace vigil::marsupial {
namespace {

/// Composite 5-point Gauss-Legendre on a geometrically graded mesh: the segment is split at the
/// closest approach to the origin and each side is cut into pieces whose length grows by a factor
/// 1.05 away from it, starting at 1e-3 of the miss distance. This resolves the 1/r peak of a pass
/// near the origin, which a uniform rule does not.
double Quadrature(const Point2& p, double u, double v, double h) {
  const Point2 e(std::cos(u), std::sin(u));
  const double x5[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                        0.9061798459386640};
  const double w5[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                        0.4786286704993665, 0.2369268850561891};
  const double ts = std::clamp(-p.dot(e) / v, 0.0, h);
  const double miss = std::max(std::fabs(p.x() * e.y() - p.y() * e.x()), 1e-12);
  auto piece = [&](double lo, double hi) {
    double sum = 0.0;
    for (int q = 0; q < 5; ++q) {
      const double t = 0.5 * (lo + hi) + 0.5 * (hi - lo) * x5[q];
      sum += 0.5 * (hi - lo) * w5[q] / (p + v * t * e).norm();
    }
    return sum;
  };
  double sum = 0.0;
  for (const double dir : {-1.0, 1.0}) {  // walk away from the closest point on both sides
    const double len = dir < 0 ? ts : h - ts;
    double a = 0.0, step = 1e-3 * miss / v;
    while (a < len) {
      const double b = std::min(len, a + step);
      sum += piece(std::min(ts + dir * a, ts + dir * b), std::max(ts + dir * a, ts + dir * b));
      a = b;
      step *= 1.05;
    }
  }
  return sum;
}

TEST(SegmentIntegral, MatchesFineQuadratureIncludingNearPasses) {
  Rng rng = MakeRng(7, 0);
  for (int trial = 0; trial < 300; ++trial) {
    const Point2 p(40.0 * (Uniform01(rng) - 0.5), 40.0 * (Uniform01(rng) - 0.5));
    // Aim close to the origin for a third of the trials: cross-track distance down to 1e-6.
    double u = -M_PI + 2.0 * M_PI * Uniform01(rng);
    if (trial % 3 == 0) {
      const double miss = std::pow(10.0, -6.0 * Uniform01(rng));
      u = std::atan2(-p.y(), -p.x()) + miss / p.norm();
    }
    const double v = 0.5 + 2.0 * Uniform01(rng), h = 30.0 * Uniform01(rng);
    const double exact = InverseDistanceIntegral(p, u, v, h).value;
    const double ref = Quadrature(p, u, v, h);
    EXPECT_NEAR(exact, ref, 1e-9 * ref) << "trial " << trial;
  }
}

TEST(SegmentIntegral, RadialSegmentsHaveTheLogForm) {
  // Straight at the origin from r0 for distance d < r0: (1/v) ln(r0 / (r0 - d)); away:
  // ln((r0+d)/r0)/v.
  const Point2 p(-3.0, 4.0);  // r0 = 5
  const double in = std::atan2(-4.0, 3.0), out = std::atan2(4.0, -3.0);
  EXPECT_NEAR(InverseDistanceIntegral(p, in, 2.0, 2.0).value, std::log(5.0 / 1.0) / 2.0, 1e-14);
  EXPECT_NEAR(InverseDistanceIntegral(p, out, 2.0, 2.0).value, std::log(9.0 / 5.0) / 2.0, 1e-14);
  // Through the origin: infinite.
  EXPECT_TRUE(std::isinf(InverseDistanceIntegral(Point2(-1, 0), 0.0, 1.0, 2.0).value));
}

TEST(SegmentIntegral, DerivativesMatchFiniteDifferences) {
  Rng rng = MakeRng(8, 0);
  for (int trial = 0; trial < 200; ++trial) {
    const Point2 p(20.0 * (Uniform01(rng) - 0.5), 20.0 * (Uniform01(rng) - 0.5));
    double u = -M_PI + 2.0 * M_PI * Uniform01(rng);
    if (trial % 4 == 0) u = std::atan2(-p.y(), -p.x());  // radial inward
    if (trial % 4 == 1) u = std::atan2(p.y(), p.x());    // radial outward
    const double v = 1.0 + Uniform01(rng);
    // inward radial segments stop short of the origin
    const double h = (trial % 4 == 0 ? 0.8 * p.norm() / v : 10.0) * Uniform01(rng);
    const SegmentIntegral s = InverseDistanceIntegral(p, u, v, h);
    const double eps = 1e-6;
    auto f = [&](const Point2& q, double uu, double hh) {
      return InverseDistanceIntegral(q, uu, v, hh).value;
    };
    const double scale = std::max(1.0, std::fabs(s.value));
    for (int d = 0; d < 2; ++d) {
      Point2 e = Point2::Zero();
      e[d] = eps;
      const double fd = (f(p + e, u, h) - f(p - e, u, h)) / (2 * eps);
      EXPECT_NEAR(s.d_start[d], fd, 1e-6 * scale) << "trial " << trial << " dP" << d;
    }
    EXPECT_NEAR(s.d_heading, (f(p, u + eps, h) - f(p, u - eps, h)) / (2 * eps), 1e-6 * scale)
        << "trial " << trial;
    if (h > eps) {
      EXPECT_NEAR(s.d_duration, (f(p, u, h + eps) - f(p, u, h - eps)) / (2 * eps), 1e-6 * scale)
          << "trial " << trial;
    }
  }
}

TEST(SegmentIntegral, NaiveQuadratureIsWrongNearTheOrigin) {
  // A pass 1e-3 from the origin along a segment of length 40: a 200-point midpoint rule (what a
  // transcription with a quadrature per segment would do) misses by more than 10 %, the closed
  // form matches the graded reference.
  const Point2 p(-20.0, 1e-3);
  const double u = 0.0, v = 1.0, h = 40.0;
  double naive = 0.0;
  const int n = 200;
  for (int i = 0; i < n; ++i) {
    const double t = (i + 0.5) * h / n;
    naive += (h / n) / (p + v * t * Point2(1.0, 0.0)).norm();
  }
  const double exact = InverseDistanceIntegral(p, u, v, h).value;
  EXPECT_NEAR(exact, Quadrature(p, u, v, h), 1e-10 * exact);
  EXPECT_NEAR(exact, 2.0 * std::asinh(20.0 / 1e-3), 1e-12 * exact);
  EXPECT_GT(std::fabs(naive - exact) / exact, 0.1);
}

}  // namespace
}  // namespace vigil::marsupial
