#pragma once
/// \file
/// The measurement and fusion model of the sensing mission (Chapter 4 on the runtime,
/// docs/sensing.md). Every time the object arrives at a node of its chain (an *epoch*), every site
/// measures once: each of its agents reads z_j = w + ε_j when the object is at the site's node and
/// z_j = ε_j otherwise, ε_j ~ N(0, σ_j²) independent (4.4); w = w̄ (MLE, §4.1.2.1) or
/// w ~ N(w̄, σ_w²) drawn once per epoch (MAP, §4.1.2.2). The planner fuses a site's readings of an
/// epoch into z̄ (4.5)/(4.19) and classifies "present" when z̄ >= β, the optimal threshold (4.36)
/// for the site's prior and combined variance: what `vigil place` and its study assume.
///
/// The noise is counter-based (seed, site, epoch, agent): a sensor that restarts, or runs in
/// another process, draws the same readings.

#include <cstdint>
#include <span>
#include <vector>

#include "sim/sensing/sensing_config.h"

namespace vigil::sim {

/// A site's classifier: the fused variance σ²_z̄ (4.16)/(4.23) and the threshold β (4.36).
struct SiteClassifier {
  double variance = 0.0;
  double threshold = 0.0;
  double miss = 0.0, false_alarm = 0.0;  ///< P(missed detection), P(false alarm) of the model
};
SiteClassifier ClassifierOf(const SensingConfig& c, const SensingSite& site);

/// The readings z_1..z_g of `site` at epoch `epoch` (object at the site's node: `present`).
std::vector<double> Readings(const SensingConfig& c, const SensingSite& site, std::uint64_t seed,
                             std::uint64_t epoch, bool present);

/// z̄ of the readings by the configured estimator (4.5)/(4.19).
double Fuse(const SensingConfig& c, const SensingSite& site, std::span<const double> z);

/// Encoding of the mission-defined payloads. WorldState.truth: (epoch, node id, time) per epoch
/// of the step. A site's log (SensorReport.detections): (epoch, time, z_1, ..., z_g) per epoch.
inline constexpr std::size_t kEpochFields = 3;
inline constexpr std::size_t kReadingHead = 2;

}  // namespace vigil::sim
