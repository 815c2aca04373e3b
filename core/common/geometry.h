#pragma once
/// \file
/// Planar geometry shared by the models: points and Euclidean distance matrices.

#include <Eigen/Core>
#include <vector>

namespace vigil {

using Point2 = Eigen::Vector2d;

/// Matrix of pairwise Euclidean distances d_ij between `points` (symmetric, zero diagonal).
inline Eigen::MatrixXd DistanceMatrix(const std::vector<Point2>& points) {
  const auto n = static_cast<Eigen::Index>(points.size());
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = i + 1; j < n; ++j) {
      d(i, j) = d(j, i) = (points[static_cast<std::size_t>(i)] - points[static_cast<std::size_t>(j)]).norm();
    }
  }
  return d;
}

}  // namespace vigil
