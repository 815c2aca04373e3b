#include "core/pursuit/intruder_model.h"

#include <cmath>
#include <limits>
#include <numeric>

namespace vigil::pursuit {

SpeedDistribution::SpeedDistribution(double mean, double sd, double band_sigmas)
    : mean_(mean), sd_(sd) {
  positive_mass_ = 1.0 - Cdf(0.0);
  min_speed_ = std::max(0.0, mean - band_sigmas * sd);
  max_speed_ = mean + band_sigmas * sd;
}

double SpeedDistribution::Cdf(double v) const {
  if (v == std::numeric_limits<double>::infinity()) return 1.0;
  return 0.5 * std::erfc(-(v - mean_) / (sd_ * std::sqrt(2.0)));
}

double SpeedDistribution::ProbabilityBetween(double lo, double hi) const {
  lo = std::max(lo, 0.0);
  if (!(hi > lo)) return 0.0;
  return std::max(0.0, (Cdf(hi) - Cdf(lo)) / positive_mass_);
}

double SpeedDistribution::PassProbability(double distance, double t_i, double t_f) const {
  if (!(t_f > t_i) || t_f <= 0.0) return 0.0;
  const double lo = distance / t_f;
  const double hi = t_i > 0.0 ? distance / t_i : std::numeric_limits<double>::infinity();
  return ProbabilityBetween(lo, hi);
}

double SpeedDistribution::Sample(Rng& rng) const {
  // Box-Muller from the portable Uniform01 (std::normal_distribution is implementation-defined).
  for (;;) {
    const double u1 = 1.0 - Uniform01(rng);
    const double u2 = Uniform01(rng);
    const double z = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
    const double v = mean_ + sd_ * z;
    if (v > 0.0) return v;
  }
}

IntruderModel IntruderModel::Uniform(const RoadNetwork& roads, SpeedDistribution speed) {
  IntruderModel m;
  const int nodes = roads.node_count();
  m.initial_.assign(static_cast<std::size_t>(nodes), 0.0);
  for (int i = 0; i < roads.stationary_count(); ++i) m.initial_[static_cast<std::size_t>(i)] = 1.0;
  m.transitions_.resize(static_cast<std::size_t>(nodes));
  for (int i = 0; i < nodes; ++i) {
    m.transitions_[static_cast<std::size_t>(i)].assign(roads.Arcs(i).size(), 1.0);
  }
  m.speed_ = speed;
  m.Normalize();
  return m;
}

double IntruderModel::Transition(const RoadNetwork& roads, int from, int to) const {
  const auto& arcs = roads.Arcs(from);
  for (std::size_t a = 0; a < arcs.size(); ++a) {
    if (arcs[a].to == to) return TransitionRow(from)[a];
  }
  return 0.0;
}

void IntruderModel::SetTransition(const RoadNetwork& roads, int from, int to, double probability) {
  const auto& arcs = roads.Arcs(from);
  auto& row = transitions_[static_cast<std::size_t>(from)];
  if (row.size() != arcs.size()) row.assign(arcs.size(), 0.0);
  for (std::size_t a = 0; a < arcs.size(); ++a) {
    if (arcs[a].to == to) row[a] = probability;
  }
}

void IntruderModel::Normalize() {
  auto normalize = [](std::vector<double>& v) {
    const double sum = std::accumulate(v.begin(), v.end(), 0.0);
    if (sum > 0.0) {
      for (double& x : v) x /= sum;
    }
  };
  normalize(initial_);
  for (auto& row : transitions_) normalize(row);
}

Validation IntruderModel::Validate(const RoadNetwork& roads) const {
  if (!(speed_.mean() > 0.0) || !std::isfinite(speed_.mean())) {
    return FieldError{"pursuit.intruder_speed_mean", "a number > 0", PrintNumber(speed_.mean())};
  }
  if (!(speed_.sd() > 0.0) || !std::isfinite(speed_.sd())) {
    return FieldError{"pursuit.intruder_speed_sd", "a number > 0", PrintNumber(speed_.sd())};
  }
  if (static_cast<int>(initial_.size()) != roads.node_count()) {
    return FieldError{"pursuit.initial", "one probability per node", ""};
  }
  double sum = 0.0;
  for (double p : initial_) {
    if (!(p >= 0.0) || !std::isfinite(p))
      return FieldError{"pursuit.initial", "probabilities >= 0", PrintNumber(p)};
    sum += p;
  }
  if (!(sum > 0.0))
    return FieldError{"pursuit.initial", "a positive probability on some stationary agent",
                      "all zero"};
  if (initial_[static_cast<std::size_t>(roads.base())] > 0.0)
    return FieldError{"pursuit.initial", "no entry at the base (node 0)", ""};
  for (int i = 0; i < roads.node_count(); ++i) {
    if (roads.IsBase(i)) continue;
    const auto& row = TransitionRow(i);
    double s = 0.0;
    for (double p : row) s += p;
    if (!(s > 0.0)) {
      return FieldError{"pursuit.transitions",
                        "a positive probability on some road leaving every stationary agent and "
                        "junction",
                        std::string("none from ") +
                            (roads.IsJunction(i) ? "junction " : "stationary[") +
                            std::to_string(roads.IsJunction(i) ? i - roads.base() - 1 : i) +
                            (roads.IsJunction(i) ? "" : "]")};
    }
  }
  return std::nullopt;
}

namespace {
int SampleIndex(const std::vector<double>& weights, Rng& rng) {
  const double u = Uniform01(rng);
  double acc = 0.0;
  int last = -1;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    if (weights[i] <= 0.0) continue;
    acc += weights[i];
    last = static_cast<int>(i);
    if (u < acc) return last;
  }
  return last;  // rounding: the last index with positive weight
}
}  // namespace

int IntruderModel::SampleEntry(Rng& rng) const { return SampleIndex(initial_, rng); }

int IntruderModel::SampleNext(const RoadNetwork& roads, int node, Rng& rng) const {
  const int a = SampleIndex(TransitionRow(node), rng);
  return a < 0 ? node : roads.Arcs(node)[static_cast<std::size_t>(a)].to;
}

}  // namespace vigil::pursuit
