#pragma once
/// \file
/// The intruder ("mobile object") of seed §3.3.2: a first-order Markov chain over the road
/// network's nodes, entering at a node drawn from the chain's initial distribution, and the
/// distance model (3.42).
///
/// (3.42) gives X_t - X_rho a variance sigma_v^2 (t - rho)^2: the variance grows with the square of
/// time, which is the law of X_t = V t for one random speed V ~ N(mu_v, sigma_v^2) per intruder,
/// not of a diffusion. vigil draws one speed per intruder, conditioned on V > 0
/// (docs/seed-notes.md).

#include <vector>

#include "core/common/field_error.h"
#include "core/common/rng.h"
#include "core/pursuit/road_network.h"

namespace vigil::pursuit {

/// V ~ N(mu, sigma^2) conditioned on V > 0: closed-form probabilities of speed intervals.
class SpeedDistribution {
 public:
  SpeedDistribution() = default;
  SpeedDistribution(double mean, double sd, double band_sigmas = 3.0);

  double mean() const { return mean_; }
  double sd() const { return sd_; }
  /// P(lo <= V <= hi | V > 0); `hi` may be +infinity.
  double ProbabilityBetween(double lo, double hi) const;
  /// The intended (3.43): P(t_i <= D / V <= t_f) = P(D / t_f <= V <= D / t_i), times measured
  /// from the moment the intruder passed the start of the distance D (t_i may be 0).
  double PassProbability(double distance, double t_i, double t_f) const;
  /// Speeds the path generator (Algorithm 3.6) treats as possible: [min, max] =
  /// mu -/+ band_sigmas * sigma (min is 0 when that is not positive: no lower bound).
  double MinSpeed() const { return min_speed_; }
  double MaxSpeed() const { return max_speed_; }
  /// Draws V > 0 (rejection of the non-positive tail; inverse-CDF free so it is portable).
  double Sample(Rng& rng) const;

 private:
  double Cdf(double v) const;
  double mean_ = 1.0, sd_ = 0.1, positive_mass_ = 1.0, min_speed_ = 0.0, max_speed_ = 0.0;
};

/// Markov model of the intruder's moves: initial distribution over nodes and row-stochastic
/// transitions along roads. The base is absorbing (an intruder that reaches it is lost).
class IntruderModel {
 public:
  IntruderModel() = default;
  /// Uniform entry over the stationary agents and uniform moves to road neighbours.
  static IntruderModel Uniform(const RoadNetwork& roads, SpeedDistribution speed);

  int node_count() const { return static_cast<int>(initial_.size()); }
  const std::vector<double>& initial() const { return initial_; }
  /// P(next = arc.to | at node), aligned with roads.Arcs(node).
  const std::vector<double>& TransitionRow(int node) const {
    return transitions_[static_cast<std::size_t>(node)];
  }
  double Transition(const RoadNetwork& roads, int from, int to) const;
  const SpeedDistribution& speed() const { return speed_; }

  void SetInitial(std::vector<double> initial) { initial_ = std::move(initial); }
  /// Sets P(to | from); rows are normalised by Normalize().
  void SetTransition(const RoadNetwork& roads, int from, int to, double probability);
  void SetSpeed(SpeedDistribution speed) { speed_ = speed; }
  /// Rescales the initial distribution and each row to sum to one.
  void Normalize();

  /// Field paths: pursuit.initial, pursuit.transitions.
  Validation Validate(const RoadNetwork& roads) const;

  /// Draws the entry node / the next node.
  int SampleEntry(Rng& rng) const;
  int SampleNext(const RoadNetwork& roads, int node, Rng& rng) const;

 private:
  std::vector<double> initial_;
  std::vector<std::vector<double>> transitions_;
  SpeedDistribution speed_;
};

}  // namespace vigil::pursuit
