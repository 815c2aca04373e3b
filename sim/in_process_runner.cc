#include "sim/in_process_runner.h"

#include <algorithm>
#include <chrono>

#include "sim/process_plan.h"

namespace vigil::sim {

std::int64_t WallNanos() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

const char* TopicName(Topic topic) {
  static const char* names[kTopicCount] = {"Clock",        "StepDone",    "AgentState",
                                           "AgentCommand", "SensorQuery", "SensorReport",
                                           "WorldState",   "MissionEvent"};
  return names[static_cast<int>(topic)];
}

TopicCounts CountTopics(const std::vector<Envelope>& step_samples) {
  TopicCounts c{};
  for (const auto& e : step_samples) ++c[static_cast<int>(e.topic())];
  return c;
}

RunOutcome RunInProcess(const MissionSpec& spec, RecordSink* sink, const std::atomic<bool>* cancel,
                        const std::function<void(std::uint64_t)>& on_step) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<ProcessHost> hosts;
  for (const auto& p : PlanProcesses(spec))
    hosts.emplace_back(p.name, p.role == Role::kWorld, MakeComponents(p, spec, sink));
  const std::uint64_t last = spec.Steps();  // steps 0..last, then the final clock
  std::vector<Envelope> previous, current, inbox;
  RunOutcome outcome{0, "completed", 0.0};
  for (std::uint64_t k = 0;; ++k) {
    Clock clock;
    clock.step = k;
    clock.time = static_cast<double>(k) * spec.runtime.step;
    clock.expected = CountTopics(previous);
    const bool interrupted = cancel != nullptr && cancel->load();
    clock.final = k > last || interrupted;
    if (interrupted) outcome.end_reason = "interrupted";
    clock.end_reason = clock.final ? outcome.end_reason : "";
    StepContext ctx{k, clock.time, spec.runtime.step, clock.final, clock.end_reason};
    current.clear();
    const std::int64_t now = WallNanos();
    for (auto& e : previous) e.rx_wall_ns = now;
    for (auto& h : hosts) {
      if (h.is_world()) current.push_back(h.StampClock(clock));
      inbox.clear();
      for (const auto& e : previous)
        if (h.Subscribes(e.topic())) inbox.push_back(e);
      auto out = h.Step(ctx, inbox);
      current.insert(current.end(), std::make_move_iterator(out.begin()),
                     std::make_move_iterator(out.end()));
    }
    if (clock.final) {
      outcome.steps = k;
      break;
    }
    std::sort(current.begin(), current.end(), ConsumeOrder);
    std::swap(previous, current);
    if (on_step) on_step(k);
  }
  outcome.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return outcome;
}

}  // namespace vigil::sim
