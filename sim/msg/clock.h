#pragma once
/// \file
/// Lock-step control messages: the world's Clock and every participant's StepDone.
///
/// Step k: the world publishes Clock{k}; every participant consumes the messages stamped k-1
/// (sorted by source, then sequence), publishes its outputs stamped k, then StepDone{k}. The world
/// publishes Clock{k+1} only when every registered participant reported StepDone{k}. Clock{k+1}
/// carries how many samples of each topic were published in step k, so a participant knows when
/// it holds all of them, whatever the delivery order of the transport.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/msg/agent.h"

namespace vigil::sim {

/// Every topic of the runtime. The order is part of the recording format: append, never renumber.
enum class Topic : std::uint8_t {
  kClock = 0,
  kStepDone = 1,
  kAgentState = 2,
  kAgentCommand = 3,
  kSensorQuery = 4,
  kSensorReport = 5,
  kWorldState = 6,
  kMissionEvent = 7,
  kPursuitBelief = 8,
};
inline constexpr int kTopicCount = 9;

/// Samples per topic (index = Topic).
using TopicCounts = std::array<std::uint32_t, kTopicCount>;

/// Stable name of a topic ("AgentState", ...), also the DDS topic name prefix.
const char* TopicName(Topic topic);

struct Clock {
  std::uint64_t step = 0;
  double time = 0.0;          ///< simulated time of the step, step * dt
  bool final = false;         ///< no step follows: consume the last inbox and stop
  bool free_running = false;  ///< paced by wall clock: nobody waits for `expected` (not filled)
  std::string end_reason;     ///< when final: "completed", "interrupted", "participant lost: ..."
  TopicCounts expected{};     ///< samples of each topic stamped step - 1 (members kept only)
  /// Members lost during step - 1 (sorted): every reader drops their samples stamped step - 1,
  /// and they are members no more. The one loss rule of docs/runtime.md, "Membership".
  std::vector<std::string> dropped;
  /// Members that take part from this step on (sorted); they consume nothing of step - 1.
  std::vector<std::string> joined;
  /// For each joining agent, its state as the world last saw it (it resumes from there).
  std::vector<AgentState> resume;

  bool operator==(const Clock&) const = default;
};

struct StepDone {
  std::string participant;  ///< process name, e.g. "agent/2"
  std::uint64_t step = 0;
  TopicCounts
      published{};  ///< samples this participant published stamped `step` (this one included)

  bool operator==(const StepDone&) const = default;
};

}  // namespace vigil::sim
