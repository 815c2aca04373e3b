#pragma once
/// \file
/// The visitation-team mission (§3.1 heuristics flown by m agents with fuel and a base, §3.3.1):
/// no ground truth besides the agents, sensors that detect nothing, and a Coordinator that sends
/// each waiting agent to the heuristic's choice among unclaimed objects, or to the base when the
/// fuel would not last to the choice and back to the base.

#include "sim/mission.h"
#include "sim/visitation/visitation_config.h"

namespace vigil::sim {

class VisitationCoordinator : public Coordinator {
 public:
  explicit VisitationCoordinator(const MissionSpec& spec)
      : spec_(spec), config_(VisitationConfig::Of(spec)) {}
  std::vector<AgentCommand> Decide(const Knowledge& k,
                                   const std::vector<std::uint32_t>& deciding) override;

 private:
  const MissionSpec& spec_;
  const VisitationConfig& config_;
};

class VisitationMission : public Mission {
 public:
  std::string Name() const override { return "visitation-team"; }
  std::unique_ptr<Coordinator> MakeCoordinator(const MissionSpec& spec) const override;
  /// Checks the mission's configuration (VisitationConfig): the heuristic and the fuel reserve.
  Validation Validate(const MissionSpec& spec) const override;
};

}  // namespace vigil::sim
