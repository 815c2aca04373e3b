#pragma once
/// \file
/// Mobile-agent messages: the state every agent publishes each step and the command that sends it
/// to its next node. Nodes are stationary-agent ids (>= 1), 0 is the base, -1 is "none", and a
/// priced fuel depot of §3.2 is DepotNode(depot id) (kDepotNodeBase + id).

#include <cstdint>
#include <vector>

namespace vigil::sim {

inline constexpr std::int32_t kBaseNode = 0;
inline constexpr std::int32_t kNoNode = -1;
/// Depot nodes start here (stationary ids stay below it: MissionSpec::Validate()).
inline constexpr std::int32_t kDepotNodeBase = 1000000;
constexpr std::int32_t DepotNode(std::uint32_t depot_id) {
  return kDepotNodeBase + static_cast<std::int32_t>(depot_id);
}
constexpr bool IsDepotNode(std::int32_t node) { return node > kDepotNodeBase; }

/// State of one mobile agent at the step's time (after it applied the commands it received).
/// `destination` is also the agent's claim: teammates exclude it (decentralized variant).
struct AgentState {
  std::uint32_t agent = 0;
  double x = 0.0, y = 0.0;
  double fuel = 0.0;
  std::int32_t at = kNoNode;           ///< node it is at, kNoNode in flight
  std::int32_t destination = kNoNode;  ///< node it flies to (or departs for now), kNoNode = none
  double arrival_time = 0.0;           ///< when it reached `at`
  bool needs_command = false;          ///< at a node with no destination
  bool out_of_fuel = false;            ///< ran dry (in flight or waiting); it no longer moves
  std::uint32_t refuels = 0;
  double fuel_used = 0.0;
  double distance = 0.0;  ///< flown so far
  std::int64_t command_latency_ns =
      0;  ///< wall clock, last command publish -> receipt (not deterministic)
  /// Fuel taken on so far: bought at depots (the world prices it, MissionEvent kPurchase) and
  /// filled at the base (free).
  double fuel_bought = 0.0;

  bool operator==(const AgentState&) const = default;
};

/// A leg of a route: fly to `node`, buying fuel up to `fuel_target` there if it is a depot.
struct Waypoint {
  std::int32_t node = kNoNode;
  double fuel_target = 0.0;  ///< as AgentCommand::fuel_target

  bool operator==(const Waypoint&) const = default;
};

/// Go to `destination` (from the planner in the central variant), then along `then`: on reaching
/// a node of the route the agent stays there for the rest of that step (the world sees the visit,
/// a sensor is queried) and departs for the next leg in the same step, without waiting for a
/// command. A command replaces the route being flown. A command naming any node that does not
/// exist is refused whole.
struct AgentCommand {
  std::uint32_t agent = 0;
  std::int32_t destination = kNoNode;
  std::int64_t sent_wall_ns = 0;  ///< wall clock at publication (not deterministic)
  /// When `destination` is a depot: buy fuel there until the tank holds this much (never beyond
  /// capacity, nothing when it already holds more). 0 = fill the tank.
  double fuel_target = 0.0;
  std::vector<Waypoint> then;  ///< legs after `destination` (empty: wait for a command there)

  bool operator==(const AgentCommand&) const = default;
};

}  // namespace vigil::sim
