#include "sim/mixed/mixed_mission.h"

namespace vigil::sim {

namespace {

/// Runs each part's ground truth in turn on the same step.
class Composite : public GroundTruth {
 public:
  explicit Composite(std::vector<std::unique_ptr<GroundTruth>> parts) : parts_(std::move(parts)) {}
  void Step(const StepContext& ctx, std::span<const Envelope> inbox, WorldState& w,
            Outbox& out) override {
    for (auto& p : parts_) p->Step(ctx, inbox, w, out);
  }

 private:
  std::vector<std::unique_ptr<GroundTruth>> parts_;
};

bool HasPair(const MissionSpec& spec) {
  const auto* c = spec.ConfigAs<MixedConfig>();
  return c != nullptr && c->has_pair;
}

}  // namespace

std::unique_ptr<GroundTruth> MixedMission::MakeGroundTruth(const MissionSpec& spec) const {
  std::vector<std::unique_ptr<GroundTruth>> parts;
  parts.push_back(SensingMission::MakeGroundTruth(spec));
  if (HasPair(spec)) parts.push_back(MarsupialMission().MakeGroundTruth(spec));
  return std::make_unique<Composite>(std::move(parts));
}

std::unique_ptr<Component> MixedMission::MakeAgent(const MissionSpec& spec,
                                                   std::uint32_t id) const {
  if (!HasPair(spec)) return nullptr;
  const auto& pair = *spec.ConfigAs<MarsupialPairConfig>();
  if (id != pair.carrier && id != pair.passenger) return nullptr;
  return MarsupialMission().MakeAgent(spec, id);
}

Validation MixedMission::Validate(const MissionSpec& spec) const {
  if (spec.ConfigAs<MixedConfig>() == nullptr)
    return FieldError{"sensing", "a sensing section (vigil place --write-scenario writes one)",
                      "none"};
  if (auto e = SensingMission::Validate(spec)) return e;
  if (HasPair(spec)) return ValidatePair(spec);
  return std::nullopt;
}

}  // namespace vigil::sim
