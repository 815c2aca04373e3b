#pragma once
/// \file
/// The tours mission (seed §3.2 flown by the runtime, docs/tours.md): stationary agents with
/// revisit deadlines, priced fuel depots in the world, and mobile agents that buy fuel at them.
/// Two plans (ToursConfig::plan):
/// - "tours": the planner flies the minimum cost-rate periodic schedule that `vigil tours` finds
///   (fuel::Solve on the scenario): each time the agent waits it gets one period of the schedule
///   as a route, with the schedule's purchases as fuel targets (the level after buying);
/// - "online": the §3.1 heuristics with a fuel guard that knows the depots and buys a full tank
///   at the cheapest depot in reach (VisitationCoordinator).

#include <cstdint>
#include <vector>

#include "core/fuel/fuel_problem.h"
#include "core/fuel/tour_search.h"
#include "sim/mission.h"
#include "sim/tours/tours_config.h"
#include "sim/visitation/visitation_mission.h"

namespace vigil::sim {

/// The §3.2 problem of a tours scenario: the stationary agents (in order), the priced depots
/// and mobile[0] as the vehicle. Location i < n is stationary[i]; n + k is depots[k].
fuel::FuelProblem FuelProblemOf(const MissionSpec& spec);

/// One period of a periodic schedule as nodes, with the fuel level to buy up to at each depot.
struct ScheduleRoute {
  std::vector<std::int32_t> nodes;  ///< node of each visit of one period
  std::vector<double> fuel_target;  ///< per visit: level after buying (depots), 0 elsewhere
  double period = 0.0;              ///< τ(L) of the schedule
  double cost_rate = 0.0;           ///< what `vigil tours` reports for it (3.35)
};

/// The schedule `vigil tours` reports for `spec` (fuel::Solve, no time budget), as nodes. The
/// fuel targets are the schedule's level after each purchase plus `margin_per_visit` for every
/// stop until the next depot and three more (the waits the lock-step adds: the rest of the
/// arrival step at each stop, and up to three steps for a command), never above the capacity.
/// Throws std::runtime_error when the search finds no schedule.
ScheduleRoute SolveScheduleRoute(const MissionSpec& spec, double margin_per_visit);

/// Flies the schedule: an agent waiting at visit i of the period gets visits i+1 .. i+L (one
/// period, back to where it is) as one route; an agent at a node the schedule does not visit
/// is sent to its first visit and then along one period. Depends on the Knowledge alone.
class ScheduleCoordinator : public Coordinator {
 public:
  explicit ScheduleCoordinator(const MissionSpec& spec);
  std::vector<AgentCommand> Decide(const Knowledge& k,
                                   const std::vector<std::uint32_t>& deciding) override;
  const ScheduleRoute& route() const { return route_; }

 private:
  ScheduleRoute route_;
};

/// The online plan is the visitation-team mission's coordinator, so the mission extends it.
class ToursMission : public VisitationMission {
 public:
  std::string Name() const override { return "tours"; }
  std::unique_ptr<Coordinator> MakeCoordinator(const MissionSpec& spec) const override;
  /// The heuristic and reserve (online), the plan's name, and for the tours plan: one mobile
  /// agent with a fuel capacity, no base, the §3.2 problem valid and a schedule found.
  Validation Validate(const MissionSpec& spec) const override;
};

}  // namespace vigil::sim
