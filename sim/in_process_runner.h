#pragma once
/// \file
/// Runs a whole process plan in one process, wired by an in-memory bus, in lock-step. The order of
/// work inside a step does not matter (every host reads only the previous step's samples, sorted
/// by source then sequence), so the samples are the ones a DDS process set produces.

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

#include "sim/components/logger.h"
#include "sim/mission_spec.h"

namespace vigil::sim {

struct RunOutcome {
  std::uint64_t steps = 0;  ///< steps simulated (Clock 0 .. steps-1)
  std::string end_reason;   ///< EndReasonText(): "completed", "interrupted", "logger lost"
  double wall_seconds = 0.0;
  std::vector<std::string> losses;  ///< members lost on the way ("agent/2 at step 200 (...)")
};

/// `cancel` (may be null) ends the run at the next step boundary with reason "interrupted".
/// `on_step` (may be empty) is called after every step with its index (progress).
/// The scenario's fault schedule (runtime.faults) is applied as the scheduler's events: a crashed
/// member stops taking part (its samples of that step dropped), a restarted one is a fresh host
/// that takes up its identity, a late one starts at its step, pauses change nothing.
RunOutcome RunInProcess(const MissionSpec& spec, RecordSink* sink, const std::atomic<bool>* cancel,
                        const std::function<void(std::uint64_t)>& on_step = {});

/// Clock.expected of the next step from the samples of a step.
TopicCounts CountTopics(const std::vector<Envelope>& step_samples);

}  // namespace vigil::sim
