#pragma once
/// \file
/// Planar geometry shared by the models: points and Euclidean distance matrices.

#include <Eigen/Core>
#include <algorithm>
#include <vector>

namespace vigil {

using Point2 = Eigen::Vector2d;

/// True when `a` and `b` are one place for every model: closer than 1e-9 relative to their size.
/// Every command refuses two stationary agents (or depots) at one place: a step between them
/// would take no time and searches and heuristics would shuttle between them forever.
inline bool SamePlace(const Point2& a, const Point2& b) {
  return (a - b).norm() <= 1e-9 * (1.0 + std::max(a.norm(), b.norm()));
}

/// Matrix of pairwise Euclidean distances d_ij between `points` (symmetric, zero diagonal).
inline Eigen::MatrixXd DistanceMatrix(const std::vector<Point2>& points) {
  const auto n = static_cast<Eigen::Index>(points.size());
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = i + 1; j < n; ++j) {
      d(i, j) = d(j, i) =
          (points[static_cast<std::size_t>(i)] - points[static_cast<std::size_t>(j)]).norm();
    }
  }
  return d;
}

}  // namespace vigil
