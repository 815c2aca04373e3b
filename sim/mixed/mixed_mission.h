#pragma once
/// \file
/// The mixed team (docs/mixed.md): the seed's heterogeneous team in one process set. Stationary
/// agents placed by `vigil place` measure a roaming intruder (the sensing mission, Chapter 4);
/// UAVs keep them within their revisit deadlines, collect their readings and buy fuel at priced
/// depots (the visitation coordinator with the depot-aware fuel guard, §3.1-3.2); a marsupial
/// carrier/passenger pair flies its solved paths about the object at the origin (Chapter 5). The
/// mission composes the three: its configuration is both the sensing one and the pair's, the
/// world runs both ground truths, the pair's agents fly their paths and every other agent takes
/// the coordinator's commands.

#include "sim/marsupial/marsupial_pair.h"
#include "sim/sensing/sensing_mission.h"

namespace vigil::sim {

struct MixedConfig : SensingConfig, MarsupialPairConfig {
  bool has_pair = false;  ///< the scenario has a marsupial_pair section
};

class MixedMission : public SensingMission {
 public:
  std::string Name() const override { return "mixed"; }
  /// The intruder of the sensing mission, and the pair's information and signal.
  std::unique_ptr<GroundTruth> MakeGroundTruth(const MissionSpec& spec) const override;
  /// The pair's agents fly their paths; the UAVs are the runtime's agents.
  std::unique_ptr<Component> MakeAgent(const MissionSpec& spec, std::uint32_t id) const override;
  /// The sensing mission's checks, and the pair's (ValidatePair) when there is one.
  Validation Validate(const MissionSpec& spec) const override;
};

}  // namespace vigil::sim
