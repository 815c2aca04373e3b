#include "sim/sensing/sensing_model.h"

#include <cmath>
#include <numbers>

#include "core/common/rng.h"
#include "core/placement/objective.h"

namespace vigil::sim {

namespace {

Eigen::MatrixXd Covariance(const SensingSite& site) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(site.variances.size()));
  for (std::size_t j = 0; j < site.variances.size(); ++j)
    v(static_cast<Eigen::Index>(j)) = site.variances[j];
  return v.asDiagonal();
}

/// A standard normal from two counter-based uniforms (Box-Muller).
double Normal(std::uint64_t key) {
  const auto u = [](std::uint64_t x) {
    return (static_cast<double>(Mix64(x) >> 11) + 0.5) * 0x1.0p-53;  // in (0, 1)
  };
  const double u1 = u(key), u2 = u(key ^ 0x9e3779b97f4a7c15ULL);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace

SiteClassifier ClassifierOf(const SensingConfig& c, const SensingSite& site) {
  SiteClassifier k;
  k.variance = placement::FusedVariance(c.estimator, Covariance(site), c.object_variance);
  k.threshold = placement::OptimalThreshold(site.prior, c.object_mean, k.variance);
  const placement::ErrorRates e =
      placement::ClassifierErrors(site.prior, c.object_mean, k.variance);
  k.miss = e.miss, k.false_alarm = e.false_alarm;
  return k;
}

std::vector<double> Readings(const SensingConfig& c, const SensingSite& site, std::uint64_t seed,
                             std::uint64_t epoch, bool present) {
  const std::uint64_t stream = DeriveSeed(seed, 0x5e4505e4ULL);
  double w = 0.0;
  if (present) {
    w = c.object_mean;
    if (c.estimator == placement::Estimator::kMap)  // the object's property this epoch
      w += std::sqrt(c.object_variance) * Normal(DeriveSeed(stream, epoch));
  }
  std::vector<double> z;
  for (std::size_t j = 0; j < site.variances.size(); ++j) {
    const std::uint64_t key = DeriveSeed(DeriveSeed(stream ^ site.stationary, epoch), j + 1);
    z.push_back(w + std::sqrt(site.variances[j]) * Normal(key));
  }
  return z;
}

double Fuse(const SensingConfig& c, const SensingSite& site, std::span<const double> z) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(z.size()));
  for (std::size_t j = 0; j < z.size(); ++j) v(static_cast<Eigen::Index>(j)) = z[j];
  const Eigen::MatrixXd r = Covariance(site);
  return c.estimator == placement::Estimator::kMle
             ? placement::MleEstimate(r, v)
             : placement::MapEstimate(r, v, c.object_mean, c.object_variance);
}

}  // namespace vigil::sim
