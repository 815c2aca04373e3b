#pragma once
/// \file
/// The sensing mission's own configuration (scenario section `sensing`, read by
/// services/convert/mission_configs.cc; written by `vigil place --write-scenario`): the sites (the
/// stationary agents that measure, each the combined sensor of the placement's agents at one
/// location, §4.1.2), the object's property and the estimator, and the Markov chain (4.1) the
/// object roams on. It extends the visitation-team configuration, whose coordinator flies the
/// visits.

#include <cstdint>
#include <utility>
#include <vector>

#include "core/placement/fusion.h"
#include "sim/visitation/visitation_config.h"

namespace vigil::sim {

/// One stationary agent that measures: the variances σ_j² of the placement's agents it holds
/// (fused into one estimate by the estimator) and the prior ρ of its location (4.33).
struct SensingSite {
  std::uint32_t stationary = 0;
  std::vector<double> variances;
  double prior = 0.0;
};

/// A road of the object's chain between scenario nodes (stationary ids, junctions included):
/// taken with `probability` from `from` (4.1), in length / object_speed time units.
struct SensingRoad {
  std::uint32_t from = 0, to = 0;
  double length = 0.0;
  double probability = 0.0;
};

struct SensingConfig : VisitationConfig {
  placement::Estimator estimator = placement::Estimator::kMle;
  double object_mean = 1.0;      ///< w̄: the value the object shows a sensor (MLE: known)
  double object_variance = 1.0;  ///< σ_w²: its prior variance (MAP)
  double object_speed = 1.0;
  std::vector<SensingSite> sites;
  /// Where the object starts: (node id, weight); the weights are normalised.
  std::vector<std::pair<std::uint32_t, double>> initial;
  std::vector<SensingRoad> roads;

  /// The configuration `spec` carries, or the defaults when it carries none.
  static const SensingConfig& Of(const MissionSpec& spec);
};

}  // namespace vigil::sim
