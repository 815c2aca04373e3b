#pragma once
/// \file
/// The cooperative surveillance and pursuit problem of seed §3.3: road network, revisit
/// deadlines, mobile agents, intruder model, costs, and the team state the planners search over.

#include <limits>
#include <vector>

#include "core/common/field_error.h"
#include "core/pursuit/intruder_model.h"
#include "core/pursuit/intruder_paths.h"
#include "core/pursuit/road_network.h"

namespace vigil::pursuit {

/// A mobile agent of §3.3.1: constant speed v, fuel capacity F and consumption rate f_c.
struct MobileAgentSpec {
  double speed = 1.0;
  double fuel_capacity = 0.0;  ///< 0 = fuel ignored (the seed's §3.3.7 runs)
  double consumption = 0.0;    ///< fuel per unit time while airborne
  double initial_fuel = 0.0;   ///< f_j(0) (3.36 has F; a scenario may start lower)
  int start_node = -1;         ///< node it starts at; -1 = the base (3.36)
};

enum class PlannerKind { kAction, kLocal };

struct PursuitProblem {
  RoadNetwork roads;
  std::vector<double> deadlines;  ///< r_i > 0, one per stationary agent
  std::vector<MobileAgentSpec> agents;
  IntruderModel intruder;
  double mission_time = 30.0;  ///< t_mission
  double search_depth = 1.0;   ///< t_search
  double beta = 1.0;           ///< cost of not capturing (3.52)
  double gamma = 1.0;          ///< cost of missed deadlines (3.52)
  /// Duration of the loiter action (u_j = p_j): the agent stays above its stationary agent,
  /// keeping its slack reset and capturing an intruder that passes.
  double loiter_dwell = 1.0;
  double stale_time = 0.0;  ///< t_stale of §3.3.5.2 (see SeedStaleTime)
  int local_search_init = 5;
  int local_search_iter = 0;
  PathOptions paths;

  int stationary_count() const { return roads.stationary_count(); }
  int agent_count() const { return static_cast<int>(agents.size()); }
  /// True when some agent has a fuel capacity: the base becomes a destination (refuel).
  bool FuelModelled() const;
  /// The longest single action: a loiter, or the longest flight of the slowest agent.
  double LongestLeg() const;
  /// Field paths are the scenario file's (stationary[i].deadline, mobile[j].speed, pursuit.*).
  Validation Validate() const;
};

/// §3.3.5.2: half the mean intruder travel time between the two stationary agents most distant
/// from one another (by road).
double SeedStaleTime(const RoadNetwork& roads, const SpeedDistribution& speed);

/// One mobile agent's state: its destination p_j, when it gets there (or ends its loiter), and
/// whether the current leg is a loiter above p_j.
struct AgentState {
  int node = 0;
  double arrival = 0.0;
  bool loitering = false;
  double fuel = 0.0;  ///< fuel on arrival (unused when fuel is ignored)
  bool operator==(const AgentState&) const = default;
};

/// y(k), f, x of the seed at time tau(k): what the planners search from.
struct TeamState {
  double time = 0.0;
  std::vector<AgentState> agents;
  std::vector<double> slack;  ///< x_i(time)
};

/// (3.36): every agent at the base with a full tank, slack = revisit deadline.
TeamState InitialState(const PursuitProblem& problem);

constexpr double kTimeEps = 1e-9;
/// True when agent `a` is at its destination at `state.time` and needs an action.
inline bool IsIdle(const TeamState& state, int a) {
  return state.agents[static_cast<std::size_t>(a)].arrival <= state.time + kTimeEps;
}

/// A team action: one destination per agent; kKeep for agents in flight (they keep their
/// destination); a destination equal to the agent's node is the loiter action.
using TeamAction = std::vector<int>;
constexpr int kKeep = -1;

struct StepOutcome {
  TeamState next;
  double cost = 0.0;                 ///< C(l) of (3.52)
  double capture_probability = 0.0;  ///< P_capture of (3.49)
  double overdue_integral = 0.0;     ///< sum over i of the integral of the overdue slack
  bool feasible = true;              ///< fuel stays >= 0
};

/// (3.37)-(3.41) and (3.52): applies `action` to `state` and advances to the next arrival.
/// Slack of a stationary agent with a loitering agent above it stays at its deadline (the intent
/// of (3.41); docs/seed-notes.md). The cost is integrated up to `cost_until` when the step ends
/// after it (the planners' horizon tau(k) + t_search: every sequence is charged over the same
/// window; docs/seed-notes.md on (3.53)).
StepOutcome ApplyStep(const PursuitProblem& problem, const TeamState& state,
                      const TeamAction& action, const InterceptionModel& interception,
                      double cost_until = std::numeric_limits<double>::infinity());

/// ApplyStep into `out`, whose vectors keep their capacity (planners call it millions of times:
/// no allocation once `out` has been used); the capture probability comes from `memo` when given
/// (it must serve `interception`). The result is ApplyStep's, bit for bit.
void ApplyStepInto(const PursuitProblem& problem, const TeamState& state, const TeamAction& action,
                   const InterceptionModel& interception, double cost_until, StepOutcome& out,
                   CaptureMemo* memo = nullptr);

/// The integral over [0, dt] of max(0, -(x0 - s)) ds: the overdue slack of one stationary agent
/// over a step, = (dt - x~(tau)) * (x_(tau+dt) + x_(tau)) / 2 of (3.52).
double OverdueIntegral(double x0, double dt);

/// Every feasible team action at `state`, in lexicographic order of the destinations: idle agents
/// choose among the stationary agents (and the base when fuel is modelled); no two agents share a
/// stationary destination; agents in flight keep theirs.
std::vector<TeamAction> TeamActions(const PursuitProblem& problem, const TeamState& state);

/// TeamActions into buffer[0, count), reusing the buffer's vectors (it grows when needed and never
/// shrinks); returns count.
std::size_t TeamActionsInto(const PursuitProblem& problem, const TeamState& state,
                            std::vector<TeamAction>& buffer);

}  // namespace vigil::pursuit
