#pragma once
/// \file
/// Mobile-agent messages: the state every agent publishes each step and the command that sends it
/// to its next node. Nodes are stationary-agent ids (>= 1), 0 is the base, -1 is "none".

#include <cstdint>

namespace vigil::sim {

inline constexpr std::int32_t kBaseNode = 0;
inline constexpr std::int32_t kNoNode = -1;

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

  bool operator==(const AgentState&) const = default;
};

/// Go to `destination` (from the planner in the central variant).
struct AgentCommand {
  std::uint32_t agent = 0;
  std::int32_t destination = kNoNode;
  std::int64_t sent_wall_ns = 0;  ///< wall clock at publication (not deterministic)

  bool operator==(const AgentCommand&) const = default;
};

}  // namespace vigil::sim
