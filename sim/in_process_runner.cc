#include "sim/in_process_runner.h"

#include <algorithm>
#include <chrono>
#include <map>

#include "sim/lockstep.h"
#include "sim/process_plan.h"

namespace vigil::sim {

std::int64_t WallNanos() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

const char* TopicName(Topic topic) {
  static const char* names[kTopicCount] = {"Clock",        "StepDone",     "AgentState",
                                           "AgentCommand", "SensorQuery",  "SensorReport",
                                           "WorldState",   "MissionEvent", "PursuitBelief"};
  return names[static_cast<int>(topic)];
}

TopicCounts CountTopics(const std::vector<Envelope>& step_samples) {
  TopicCounts c{};
  for (const auto& e : step_samples) ++c[static_cast<int>(e.topic())];
  return c;
}

namespace {
bool LoggerRestartsAfter(const MissionSpec& spec, const std::string& logger, std::uint64_t step) {
  for (const auto& f : spec.runtime.faults)
    if (f.participant == logger && f.kind == FaultKind::kRestart && f.step > step) return true;
  return false;
}
}  // namespace

RunOutcome RunInProcess(const MissionSpec& spec, RecordSink* sink, const std::atomic<bool>* cancel,
                        const std::function<void(std::uint64_t)>& on_step) {
  const auto start = std::chrono::steady_clock::now();
  Lockstep sched(spec);
  // One host per plan entry; absent members have none until they join.
  std::map<std::string, ProcessHost> hosts;
  std::string world, logger;
  auto make_host = [&](const ProcessSpec& p) {
    hosts.erase(p.name);
    hosts.emplace(p.name,
                  ProcessHost(p.name, p.role == Role::kWorld, MakeComponents(p, spec, sink)));
  };
  for (const auto& p : sched.plan()) {
    if (p.role == Role::kWorld) world = p.name;
    if (p.role == Role::kLogger) logger = p.name;
    if (p.role == Role::kWorld || sched.IsActive(p.name)) make_host(p);
  }
  const std::uint64_t last = spec.Steps();  // steps 0..last, then the final clock
  std::vector<Envelope> previous, current, inbox;
  RunOutcome outcome{0, EndReasonText(EndReason::kCompleted), 0.0, {}};
  std::optional<EndReason> end;
  for (std::uint64_t k = 0;; ++k) {
    for (const auto& n : sched.JoinsDue()) sched.RequestJoin(n);
    if (cancel != nullptr && cancel->load() && !end) end = EndReason::kInterrupted;
    if (k > last && !end) end = EndReason::kCompleted;
    Clock clock = sched.OpenStep(end);
    if (clock.final) outcome.end_reason = clock.end_reason;
    // Joiners are fresh hosts (a restart takes up the old identity with the world's last view).
    for (const auto& n : clock.joined)
      for (const auto& p : sched.plan())
        if (p.name == n) make_host(p);
    for (const auto& n : clock.dropped) hosts.erase(n);
    const auto crashes = sched.CrashesNow();
    StepContext ctx{k, clock.time, spec.runtime.step, clock.final, clock.end_reason};
    ctx.dropped = clock.dropped;
    ctx.joined = clock.joined;
    ctx.resume = clock.resume;
    current.clear();
    const std::int64_t now = WallNanos();
    for (auto& e : previous) e.rx_wall_ns = now;
    for (auto& [name, h] : hosts) {
      // A crash at k: the member takes no part in step k (the logger's crash is held, not felt).
      if (name != logger && std::find(crashes.begin(), crashes.end(), name) != crashes.end())
        continue;
      const bool joining = std::binary_search(clock.joined.begin(), clock.joined.end(), name);
      if (h.is_world()) current.push_back(h.StampClock(clock));
      inbox.clear();
      if (!joining)
        for (const auto& e : previous)
          if (h.Subscribes(e.topic()) && !DroppedBy(clock, e)) inbox.push_back(e);
      if (h.is_world()) sched.ObserveInbox(inbox);
      auto out = h.Step(ctx, inbox);
      if (h.is_world()) {
        sched.AddWorldOutputs(out);
      } else {
        for (const auto& e : out)
          if (const auto* d = std::get_if<StepDone>(&e.payload)) sched.Report(*d);
      }
      current.insert(current.end(), std::make_move_iterator(out.begin()),
                     std::make_move_iterator(out.end()));
    }
    if (clock.final) {
      outcome.steps = k;
      break;
    }
    if (std::find(crashes.begin(), crashes.end(), logger) != crashes.end() &&
        !LoggerRestartsAfter(spec, logger, k))
      end = EndReason::kLoggerLost;  // nobody brings a logger back: the DDS world's grace ends it
    std::sort(current.begin(), current.end(), ConsumeOrder);
    std::swap(previous, current);
    if (on_step) on_step(k);
  }
  outcome.losses = sched.LossLog();
  outcome.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return outcome;
}

}  // namespace vigil::sim
