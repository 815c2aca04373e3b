#include "core/placement/fusion.h"

#include <Eigen/Cholesky>

namespace vigil::placement {

double SensorInformation(const Eigen::MatrixXd& r) {
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(r.rows());
  return ones.dot(r.ldlt().solve(ones));
}

Eigen::RowVectorXd MleWeights(const Eigen::MatrixXd& r) {
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(r.rows());
  const Eigen::VectorXd rinv1 = r.ldlt().solve(ones);  // R⁻¹1 = (1ᵀR⁻¹)ᵀ, R symmetric
  return (rinv1 / ones.dot(rinv1)).transpose();
}

double MleEstimate(const Eigen::MatrixXd& r, const Eigen::VectorXd& z) {
  return MleWeights(r).dot(z.transpose());
}

double MleVariance(const Eigen::MatrixXd& r) { return 1.0 / SensorInformation(r); }

double MapEstimate(const Eigen::MatrixXd& r, const Eigen::VectorXd& z, double w_mean,
                   double w_var) {
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(r.rows());
  const Eigen::VectorXd rinv1 = r.ldlt().solve(ones);
  return (w_mean + w_var * rinv1.dot(z)) / (1.0 + w_var * ones.dot(rinv1));
}

double MapVariance(const Eigen::MatrixXd& r, double w_var) {
  return w_var / (1.0 + w_var * SensorInformation(r));
}

double FusedVariance(Estimator estimator, const Eigen::MatrixXd& r, double w_var) {
  return estimator == Estimator::kMle ? MleVariance(r) : MapVariance(r, w_var);
}

}  // namespace vigil::placement
