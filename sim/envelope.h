#pragma once
/// \file
/// One sample on one topic, as every transport carries it: the payload plus the stamps that fix
/// its place in a run (step, simulated time, source, per-source sequence). Messages of a step are
/// consumed sorted by (source, seq), which makes a run independent of delivery timing.
///
/// Extending: a mission that needs a new message type adds a struct to a sim/msg/ header, a
/// Topic value (clock.h), an alternative here, a Protobuf mirror (idl/proto/recording.proto) and
/// an IDL mirror (idl/dds/), with their conversions; docs/development.md, "Add a topic", lists
/// every file (ten places).

#include <cstdint>
#include <string>
#include <variant>

#include "sim/msg/agent.h"
#include "sim/msg/belief.h"
#include "sim/msg/clock.h"
#include "sim/msg/mission.h"
#include "sim/msg/sensor.h"

namespace vigil::sim {

/// Alternatives in Topic order: index() == static_cast<int>(topic).
using Payload = std::variant<Clock, StepDone, AgentState, AgentCommand, SensorQuery, SensorReport,
                             WorldState, MissionEvent, PursuitBelief>;

inline Topic TopicOf(const Payload& p) { return static_cast<Topic>(p.index()); }

struct Envelope {
  std::uint64_t step = 0;
  double time = 0.0;
  std::string source;     ///< process name of the publisher
  std::uint64_t seq = 0;  ///< per-source sequence over all topics, from 0
  std::int64_t wall_ns =
      0;  ///< wall clock at publication (not deterministic; ignored by comparisons)
  std::int64_t rx_wall_ns = 0;  ///< wall clock at receipt, set by the transport (not recorded)
  /// Who really published it, as the transport knows (DDS: the participant's GUID prefix; empty
  /// in one process). Not recorded: the world checks it against the member it admitted.
  std::string origin;
  Payload payload;

  Topic topic() const { return TopicOf(payload); }
};

/// The consumption order of a step: by source, then sequence.
inline bool ConsumeOrder(const Envelope& a, const Envelope& b) {
  if (a.source != b.source) return a.source < b.source;
  return a.seq < b.seq;
}

/// Nanoseconds of CLOCK_REALTIME (wall stamps; same host so comparable across processes).
std::int64_t WallNanos();

}  // namespace vigil::sim
