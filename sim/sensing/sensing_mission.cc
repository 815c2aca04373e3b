#include "sim/sensing/sensing_mission.h"

#include <cmath>
#include <limits>
#include <set>

#include "core/common/rng.h"

namespace vigil::sim {

const SensingConfig& SensingConfig::Of(const MissionSpec& spec) {
  static const SensingConfig defaults;
  const auto* c = spec.ConfigAs<SensingConfig>();
  return c != nullptr ? *c : defaults;
}

const SensingSite* SiteOf(const SensingConfig& c, std::uint32_t id) {
  for (const auto& s : c.sites)
    if (s.stationary == id) return &s;
  return nullptr;
}

namespace {

/// The roaming object: it arrives at a node (an epoch), takes a road out of it by the chain's
/// probabilities, and arrives at the road's end length / speed later. WorldState.truth lists the
/// step's epochs as (epoch, node id, time).
class SensingTruth : public GroundTruth {
 public:
  explicit SensingTruth(const MissionSpec& spec)
      : config_(SensingConfig::Of(spec)), rng_(MakeRng(spec.seed, 0x0b1ec7ULL)) {
    double total = 0.0;
    for (const auto& [node, weight] : config_.initial) total += weight;
    double u = Uniform01(rng_) * total, acc = 0.0;
    node_ = config_.initial.empty() ? 0 : config_.initial.back().first;
    for (const auto& [node, weight] : config_.initial) {
      acc += weight;
      if (u < acc) {
        node_ = node;
        break;
      }
    }
  }

  void Step(const StepContext&, std::span<const Envelope>, WorldState& w, Outbox&) override {
    while (arrival_ <= w.time + 1e-12) {
      w.truth.push_back(static_cast<double>(epoch_));
      w.truth.push_back(static_cast<double>(node_));
      w.truth.push_back(arrival_);
      ++epoch_;
      Move();
    }
  }

 private:
  void Move() {
    double total = 0.0;
    for (const auto& r : config_.roads)
      if (r.from == node_) total += r.probability;
    const double u = Uniform01(rng_) * total;
    double acc = 0.0;
    const SensingRoad* chosen = nullptr;
    for (const auto& r : config_.roads) {
      if (r.from != node_ || r.probability <= 0) continue;
      chosen = &r;
      acc += r.probability;
      if (u < acc) break;
    }
    if (chosen == nullptr) {  // Validate() refuses a node without a road out
      arrival_ = std::numeric_limits<double>::infinity();
      return;
    }
    arrival_ += chosen->length / config_.object_speed;
    node_ = chosen->to;
  }

  const SensingConfig& config_;
  Rng rng_;
  std::uint32_t node_ = 0;
  double arrival_ = 0.0;
  std::uint64_t epoch_ = 0;
};

/// A site: one reading per agent it holds at every epoch, logged as (epoch, time, z...).
class SensingSensor : public SensorModel {
 public:
  SensingSensor(const MissionSpec& spec, const SensingSite& site)
      : config_(SensingConfig::Of(spec)), site_(site), seed_(spec.seed) {}
  std::vector<double> Observe(const WorldState& w) override {
    std::vector<double> log;
    for (std::size_t i = 0; i + kEpochFields <= w.truth.size(); i += kEpochFields) {
      const auto epoch = static_cast<std::uint64_t>(w.truth[i]);
      const bool present = static_cast<std::uint32_t>(w.truth[i + 1]) == site_.stationary;
      log.push_back(w.truth[i]);
      log.push_back(w.truth[i + 2]);
      for (const double z : Readings(config_, site_, seed_, epoch, present)) log.push_back(z);
    }
    return log;
  }

 private:
  const SensingConfig& config_;
  const SensingSite& site_;
  std::uint64_t seed_;
};

}  // namespace

SensingCoordinator::SensingCoordinator(const MissionSpec& spec)
    : VisitationCoordinator(spec), config_(SensingConfig::Of(spec)) {}

void SensingCoordinator::Observe(const Knowledge& k) {
  for (const auto& r : k.reports) {
    const SensingSite* site = SiteOf(config_, r.stationary);
    if (site == nullptr) continue;
    const SiteClassifier classifier = ClassifierOf(config_, *site);
    const std::size_t width = kReadingHead + site->variances.size();
    auto& e = estimates_[r.stationary];
    for (std::size_t i = 0; i + width <= r.detections.size(); i += width) {
      const std::span<const double> z(r.detections.data() + i + kReadingHead,
                                      site->variances.size());
      e.epoch = static_cast<std::uint64_t>(r.detections[i]);
      e.time = r.detections[i + 1];
      e.fused = Fuse(config_, *site, z);
      e.present = e.fused >= classifier.threshold;
      ++e.readings;
      e.detections += e.present;
    }
  }
}

std::unique_ptr<Coordinator> SensingMission::MakeCoordinator(const MissionSpec& spec) const {
  return std::make_unique<SensingCoordinator>(spec);
}

std::unique_ptr<GroundTruth> SensingMission::MakeGroundTruth(const MissionSpec& spec) const {
  return std::make_unique<SensingTruth>(spec);
}

std::unique_ptr<SensorModel> SensingMission::MakeSensorModel(const MissionSpec& spec,
                                                             std::uint32_t stationary) const {
  const SensingSite* site = SiteOf(SensingConfig::Of(spec), stationary);
  if (site == nullptr) return nullptr;
  return std::make_unique<SensingSensor>(spec, *site);
}

Validation SensingMission::Validate(const MissionSpec& spec) const {
  if (auto e = VisitationMission::Validate(spec)) return e;
  const auto* c = spec.ConfigAs<SensingConfig>();
  if (c == nullptr)
    return FieldError{"sensing", "a sensing section (vigil place --write-scenario writes one)",
                      "none"};
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(c->object_mean))
    return FieldError{"sensing.object_mean", "a number > 0", PrintNumber(c->object_mean)};
  if (!positive(c->object_variance))
    return FieldError{"sensing.object_variance", "a number > 0", PrintNumber(c->object_variance)};
  if (!positive(c->object_speed))
    return FieldError{"sensing.object_speed", "a number > 0", PrintNumber(c->object_speed)};
  for (std::size_t i = 0; i < spec.stationary.size(); ++i)
    if (SiteOf(*c, spec.stationary[i].id) == nullptr)
      return FieldError{"sensing.sites", "a site for every stationary agent that is not a junction",
                        "none for stationary id " + std::to_string(spec.stationary[i].id)};
  for (std::size_t i = 0; i < c->sites.size(); ++i) {
    const auto& s = c->sites[i];
    if (spec.StationaryIndex(s.stationary) < 0)
      return FieldError{FieldPath("sensing.sites", i, "stationary"),
                        "the id of a stationary agent (not a junction)",
                        std::to_string(s.stationary)};
    if (s.variances.empty())
      return FieldError{FieldPath("sensing.sites", i, "variances"), "at least one variance",
                        "none"};
    for (const double v : s.variances)
      if (!positive(v))
        return FieldError{FieldPath("sensing.sites", i, "variances"), "numbers > 0",
                          PrintNumber(v)};
    if (!(s.prior > 0 && s.prior < 1))
      return FieldError{FieldPath("sensing.sites", i, "prior"), "a probability in (0, 1)",
                        PrintNumber(s.prior)};
  }
  if (c->initial.empty())
    return FieldError{"sensing.initial", "where the object may start (node, weight)", "none"};
  std::set<std::uint32_t> ends, starts;
  for (std::size_t i = 0; i < c->roads.size(); ++i) {
    const auto& r = c->roads[i];
    if (!positive(r.length))
      return FieldError{FieldPath("sensing.transitions", i, "length"), "a road of length > 0",
                        PrintNumber(r.length)};
    if (!(r.probability >= 0) || !std::isfinite(r.probability))
      return FieldError{FieldPath("sensing.transitions", i, "probability"), "a number >= 0",
                        PrintNumber(r.probability)};
    if (r.probability > 0) starts.insert(r.from);
    ends.insert(r.to);
  }
  for (const auto& [node, weight] : c->initial) ends.insert(node);
  for (const std::uint32_t n : ends)
    if (!starts.count(n))
      return FieldError{"sensing.transitions",
                        "a road with a positive probability out of every node the object reaches",
                        "none out of node " + std::to_string(n)};
  return std::nullopt;
}

}  // namespace vigil::sim
