#pragma once
/// \file
/// The visitation-team mission (§3.1 heuristics flown by m agents with fuel and a base, §3.3.1):
/// no ground truth besides the agents, sensors that detect nothing, and a Coordinator that sends
/// each waiting agent to the heuristic's choice among unclaimed objects, or to refuel when the
/// fuel would not last to the choice and on to the nearest refuelling place (the base, or a
/// priced depot of the tours mission).

#include <utility>
#include <vector>

#include "sim/mission.h"
#include "sim/msg/agent.h"
#include "sim/visitation/visitation_config.h"

namespace vigil::sim {

/// Where an agent can take on fuel: the base (free) and the priced depots (§3.2).
struct RefuelPlace {
  std::int32_t node = kNoNode;
  Point2 position = Point2::Zero();
  double price = 0.0;
};
/// The base (when there is one) and every depot of `spec`, in that order.
std::vector<RefuelPlace> RefuelPlaces(const MissionSpec& spec);
/// The place nearest to `from` and its distance (kNoNode and infinity when there is none).
std::pair<std::int32_t, double> NearestPlace(const std::vector<RefuelPlace>& places,
                                             const Point2& from);
/// The cheapest place within `range` of `from` (ties: the nearest), or the nearest place when
/// none is in range.
std::int32_t CheapestReachable(const std::vector<RefuelPlace>& places, const Point2& from,
                               double range);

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
