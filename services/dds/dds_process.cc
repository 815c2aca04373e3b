#include "services/dds/dds_process.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <iostream>
#include <memory>
#include <set>
#include <thread>

#include "scenario.pb.h"
#include "services/convert/runtime_convert.h"
#include "services/dds/dds_transport.h"
#include "services/io/input_error.h"
#include "services/io/json_message.h"
#include "services/io/recording.h"

#ifndef VIGIL_BUILD_REVISION
#define VIGIL_BUILD_REVISION "unknown"
#endif

namespace vigil::ddsbus {

namespace {

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop.store(true); }

struct Endpoints {
  std::vector<sim::Topic> pubs, subs;
};

// What a plan entry writes and reads over DDS (its components' topics plus the lock-step ones).
Endpoints EndpointsOf(const sim::ProcessSpec& p, const sim::MissionSpec& spec) {
  sim::ProcessHost host(p.name, p.role == sim::Role::kWorld, sim::MakeComponents(p, spec, nullptr));
  Endpoints e{host.Publications(), host.Subscriptions()};
  const sim::Topic extra = p.role == sim::Role::kWorld ? sim::Topic::kStepDone : sim::Topic::kClock;
  if (std::find(e.subs.begin(), e.subs.end(), extra) == e.subs.end()) e.subs.push_back(extra);
  return e;
}

bool Has(const std::vector<sim::Topic>& v, sim::Topic t) {
  return std::find(v.begin(), v.end(), t) != v.end();
}

// Remote endpoints each of our topics must match before the run may start.
std::string UnmatchedEndpoints(const DdsTransport& tr, const std::string& self,
                               const std::vector<sim::ProcessSpec>& plan,
                               const sim::MissionSpec& spec) {
  std::map<std::string, Endpoints> all;
  for (const auto& p : plan) all[p.name] = EndpointsOf(p, spec);
  const auto& mine = all[self];
  std::string missing;
  for (int i = 0; i < sim::kTopicCount; ++i) {
    const auto t = static_cast<sim::Topic>(i);
    int writers = 0, readers = 0;
    for (const auto& [name, e] : all) {
      if (name == self) continue;
      writers += Has(e.pubs, t);
      readers += Has(e.subs, t);
    }
    if (Has(mine.subs, t) && tr.MatchedWriters(t) < writers)
      missing += std::string(" ") + sim::TopicName(t) + " writers " +
                 std::to_string(tr.MatchedWriters(t)) + "/" + std::to_string(writers) + ";";
    if (Has(mine.pubs, t) && tr.MatchedReaders(t) < readers)
      missing += std::string(" ") + sim::TopicName(t) + " readers " +
                 std::to_string(tr.MatchedReaders(t)) + "/" + std::to_string(readers) + ";";
  }
  return missing;
}

std::vector<sim::Envelope> TakeStep(Received& rx, std::uint64_t step,
                                    const sim::ProcessHost& host) {
  std::vector<sim::Envelope> inbox;
  auto it = rx.by_step.find(step);
  if (it != rx.by_step.end()) {
    for (auto& e : it->second)
      if (host.Subscribes(e.topic())) inbox.push_back(std::move(e));
    rx.by_step.erase(it);
  }
  rx.counts.erase(step);
  std::sort(inbox.begin(), inbox.end(), sim::ConsumeOrder);
  return inbox;
}

// Free-running: everything that arrived up to `step`, in (step, source, seq) order.
std::vector<sim::Envelope> TakeUpTo(Received& rx, std::uint64_t step,
                                    const sim::ProcessHost& host) {
  std::vector<sim::Envelope> inbox;
  while (!rx.by_step.empty() && rx.by_step.begin()->first <= step) {
    auto part = TakeStep(rx, rx.by_step.begin()->first, host);
    inbox.insert(inbox.end(), part.begin(), part.end());
  }
  return inbox;
}

void PublishAll(DdsTransport& tr, const sim::ProcessHost& host,
                const std::vector<sim::Envelope>& out) {
  for (const auto& e : out) {
    tr.Publish(e);
    if (host.Subscribes(e.topic())) tr.Loopback(e);
  }
}

std::string Joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

// Prints "NAME: error: ..." and returns the exit code.
int Fail(const std::string& name, const std::string& what, int code) {
  std::cerr << "vigil-" << name.substr(0, name.find('/')) << " (" << name << "): error: " << what
            << "\n";
  return code;
}

/// Joins the domain; on failure prints why and returns the exit code (2: bad profile or
/// arguments, 1: anything else), else 0.
int OpenTransport(const ProcessOptions& o, const std::string& self,
                  std::unique_ptr<DdsTransport>* tr) {
  try {
    *tr = std::make_unique<DdsTransport>(o.domain, self, o.profile);
  } catch (const std::invalid_argument& e) {
    return Fail(self, e.what(), 2);
  } catch (const std::exception& e) {
    return Fail(self, e.what(), 1);
  }
  return 0;
}

}  // namespace

void InstallStopHandlers() {
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
}

std::string MemberName(sim::Role role, const std::vector<std::uint32_t>& ids) {
  std::string n = sim::RoleName(role);
  if (!ids.empty()) n += "/" + std::to_string(ids.front());
  if (ids.size() > 1) n += "-" + std::to_string(ids.back());
  return n;
}

int RunWorld(const ProcessOptions& o) {
  const std::string self = "world";
  sim::MissionSpec spec;
  std::string json;
  try {
    spec = convert::LoadMissionSpec(o.scenario, &json);
    if (!o.variant.empty() && !sim::ParseVariant(o.variant, &spec.runtime.variant))
      throw io::InputError("--variant", "", "expected central or decentralized, got " + o.variant);
    if (o.mission_time > 0) spec.runtime.mission_time = o.mission_time;
    if (auto e = spec.Validate()) throw io::InputError("--mission-time", *e);
  } catch (const io::InputError& e) {
    return Fail(self, e.what(), 2);
  }
  const auto plan = sim::PlanProcesses(spec);
  std::vector<std::string> members, participants;
  for (const auto& p : plan) {
    participants.push_back(p.name);
    if (p.role != sim::Role::kWorld) members.push_back(p.name);
  }
  std::unique_ptr<DdsTransport> tr;
  if (const int rc = OpenTransport(o, self, &tr)) return rc;
  sim::ProcessHost host(self, true, sim::MakeComponents(plan.front(), spec, nullptr));
  const auto ep = EndpointsOf(plan.front(), spec);
  tr->CreateEndpoints(ep.pubs, ep.subs);
  tr->SubscribeConfig();
  RunConfig config;
  char hostname[64] = {0};
  gethostname(hostname, sizeof hostname - 1);
  config.run_id = std::string(hostname) + "-" + std::to_string(getpid()) + "-" +
                  std::to_string(sim::WallNanos());
  config.scenario_json = json;
  config.variant = sim::VariantName(spec.runtime.variant);
  config.mission = spec.runtime.mission;
  config.mission_time = spec.runtime.mission_time;
  config.participants = participants;
  tr->PublishConfig(config, spec);

  // Discovery: every member ready (its endpoints matched), ours matched, no second world.
  std::string foreign;
  const bool ready = tr->Wait(
      [&](Received& rx) {
        foreign = rx.foreign_config;
        if (!foreign.empty()) return true;
        for (const auto& m : members)
          if (!rx.ready.count(m)) return false;
        return UnmatchedEndpoints(*tr, self, plan, spec).empty();
      },
      o.discovery_timeout, &g_stop);
  if (!foreign.empty())
    return Fail(self,
                "domain " + std::to_string(o.domain) + " is in use by another process set (run " +
                    foreign + "): pick another --domain",
                1);
  if (g_stop) return Fail(self, "interrupted before the run started", 130);
  if (!ready) {
    std::vector<std::string> missing;
    tr->With([&](Received& rx) {
      for (const auto& m : members)
        if (!rx.ready.count(m)) missing.push_back(m);
    });
    return Fail(
        self,
        "not every participant joined within " + std::to_string(o.discovery_timeout) +
            " s; missing: " +
            (missing.empty() ? "(none; unmatched:" + UnmatchedEndpoints(*tr, self, plan, spec) + ")"
                             : Joined(missing)) +
            ". Start them on domain " + std::to_string(o.domain) +
            " with the same profile (or use vigil launch)",
        1);
  }
  tr->With([](Received& rx) { rx.problems.clear(); });

  const bool free_running = o.rate_hz > 0;
  const std::uint64_t last = spec.Steps();
  const double dt = spec.runtime.step;
  std::string reason = "completed";
  std::vector<std::string> lost;
  std::string problems;
  sim::TopicCounts previous{};
  const auto start = std::chrono::steady_clock::now();
  std::uint64_t k = 0;
  for (;; ++k) {
    if (g_stop && reason == "completed") reason = "interrupted";
    sim::Clock clock{
        k,       static_cast<double>(k) * dt, k > last || reason != "completed", free_running, "",
        previous};
    if (clock.final) clock.end_reason = reason;
    const sim::Envelope ce = host.StampClock(clock);
    tr->Publish(ce);
    if (clock.final) break;
    const sim::StepContext ctx{k, clock.time, dt, false, ""};
    std::vector<sim::Envelope> inbox;
    if (k > 0 && !free_running) {
      const auto want = previous[static_cast<int>(sim::Topic::kAgentState)];
      tr->Wait(
          [&](Received& rx) {
            return rx.counts[k - 1][static_cast<int>(sim::Topic::kAgentState)] >= want;
          },
          spec.runtime.step_timeout, &g_stop);
    }
    if (k > 0)
      tr->With([&](Received& rx) {
        inbox = free_running ? TakeUpTo(rx, k - 1, host) : TakeStep(rx, k - 1, host);
      });
    const auto out = host.Step(ctx, inbox);
    PublishAll(*tr, host, out);
    sim::TopicCounts counts{};
    ++counts[static_cast<int>(sim::Topic::kClock)];
    for (const auto& e : out) ++counts[static_cast<int>(e.topic())];
    if (free_running) {
      std::this_thread::sleep_until(
          start + std::chrono::duration<double>(static_cast<double>(k + 1) / o.rate_hz));
      continue;
    }
    // Every member's StepDone{k}, or the run ends naming who is missing.
    std::set<std::string> done;
    auto all_done = [&](Received& rx) {
      done.clear();
      for (const auto& e : rx.by_step[k])
        if (const auto* d = std::get_if<sim::StepDone>(&e.payload)) done.insert(d->participant);
      return done.size() >= members.size();
    };
    bool ok = tr->Wait([&](Received& rx) { return all_done(rx) || !rx.problems.empty(); },
                       spec.runtime.step_timeout, &g_stop);
    if (ok && done.size() < members.size())
      ok = tr->Wait(all_done, 1.0, &g_stop);  // a problem: grace
    // Step k's samples: ours plus what every StepDone announced (a lost member's are not counted,
    // so the others do not wait for them at the final clock).
    tr->With([&](Received& rx) {
      for (const auto& e : rx.by_step[k])
        if (const auto* d = std::get_if<sim::StepDone>(&e.payload))
          for (int t = 0; t < sim::kTopicCount; ++t) counts[t] += d->published[t];
      if (!ok && !g_stop) problems = Joined(rx.problems);
    });
    previous = counts;
    if (!ok && !g_stop) {
      for (const auto& m : members)
        if (!done.count(m)) lost.push_back(m);
      reason = "participant lost: " + Joined(lost);
      // Samples a lost member published before dying are in the step too: count what arrived.
      tr->With([&](Received& rx) {
        sim::TopicCounts own{};
        ++own[static_cast<int>(sim::Topic::kClock)];
        for (const auto& e : out) ++own[static_cast<int>(e.topic())];
        for (int t = 0; t < sim::kTopicCount; ++t)
          previous[t] = std::max(previous[t], own[t] + rx.counts[k][t]);
      });
    }
  }
  const double loop_wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // Final: wait for the members still alive to consume the last step (the logger closes the file).
  std::vector<std::string> alive;
  for (const auto& m : members)
    if (std::find(lost.begin(), lost.end(), m) == lost.end()) alive.push_back(m);
  const bool all_final = tr->Wait(
      [&](Received& rx) {
        std::size_t n = 0;
        for (const auto& e : rx.by_step[k])
          if (std::holds_alternative<sim::StepDone>(e.payload)) ++n;
        return n >= alive.size();
      },
      10.0);
  // A member's final StepDone means it consumed the final Clock and everything before it, so
  // nothing of ours is still in flight. Waiting for acknowledgements then only waits for readers
  // of members that already left (until their lease expires): about 3 s per run for nothing.
  if (!all_final) tr->Flush(2.0);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cerr << "vigil-world: " << reason << " after " << k << " steps in " << loop_wall << " s ("
            << static_cast<double>(k) / std::max(loop_wall, 1e-9) << " steps/s), then "
            << wall - loop_wall << " s for the last StepDones and acknowledgements\n";
  if (reason == "completed") return 0;
  if (reason == "interrupted") return 130;
  return Fail(self,
              reason + " (" +
                  (problems.empty()
                       ? "no StepDone within " + std::to_string(spec.runtime.step_timeout) + " s"
                       : problems) +
                  "); the recording ends at step " + std::to_string(k),
              1);
}

int RunMember(sim::Role role, const std::vector<std::uint32_t>& ids, const ProcessOptions& o) {
  const std::string self = MemberName(role, ids);
  std::unique_ptr<DdsTransport> tr;
  if (const int rc = OpenTransport(o, self, &tr)) return rc;
  tr->SubscribeConfig();
  RunConfig config;
  if (!tr->Wait([&](Received& rx) { return rx.has_config; }, o.discovery_timeout, &g_stop)) {
    if (g_stop) return 130;
    return Fail(
        self,
        "no world announced a mission on domain " + std::to_string(o.domain) + " within " +
            std::to_string(o.discovery_timeout) +
            " s: start vigil-world with the same --domain and profile (or use vigil launch)",
        1);
  }
  tr->With([&](Received& rx) { config = rx.config; });
  sim::MissionSpec spec;
  try {
    pb::Scenario sc;
    io::ParseJsonMessage(config.scenario_json, "MissionConfig.scenario_json", &sc);
    sc.mutable_runtime()->set_variant(config.variant);
    sc.mutable_runtime()->set_mission_time(config.mission_time);
    spec = convert::ToMissionSpec(sc, "MissionConfig.scenario_json");
  } catch (const io::InputError& e) {
    return Fail(self, e.what(), 2);
  }
  const auto plan = sim::PlanProcesses(spec);
  const auto me = std::find_if(plan.begin(), plan.end(),
                               [&](const sim::ProcessSpec& p) { return p.name == self; });
  if (me == plan.end()) {
    std::vector<std::string> names;
    for (const auto& p : plan) names.push_back(p.name);
    return Fail(self,
                "this run has no process named " + self + " (its processes: " + Joined(names) + ")",
                2);
  }
  std::unique_ptr<io::RecordingWriter> writer;
  if (role == sim::Role::kLogger) {
    try {
      writer = std::make_unique<io::RecordingWriter>(
          o.out, io::MakeRecordingHeader(spec, config.scenario_json, "dds", config.participants,
                                         VIGIL_BUILD_REVISION));
    } catch (const std::exception& e) {
      return Fail(self, e.what(), 1);
    }
  }
  sim::ProcessHost host(self, false, sim::MakeComponents(*me, spec, writer.get()));
  const auto ep = EndpointsOf(*me, spec);
  tr->CreateEndpoints(ep.pubs, ep.subs);
  if (!tr->Wait([&](Received&) { return UnmatchedEndpoints(*tr, self, plan, spec).empty(); },
                o.discovery_timeout, &g_stop)) {
    if (g_stop) return 130;
    return Fail(self,
                "endpoints did not match within " + std::to_string(o.discovery_timeout) +
                    " s:" + UnmatchedEndpoints(*tr, self, plan, spec) +
                    " (are all processes of the run started, on the same domain and profile?)",
                1);
  }
  sim::Envelope ready;
  ready.step = kReadyStep;
  ready.source = self;
  ready.wall_ns = sim::WallNanos();
  ready.payload = sim::StepDone{self, kReadyStep, {}};
  tr->Publish(ready);

  const double clock_timeout = 3 * spec.runtime.step_timeout + 10;
  for (std::uint64_t next = 0;; ++next) {
    sim::Clock clock;
    std::string world_problem;
    const auto has_clock = [&](Received& rx) {
      for (const auto& e : rx.by_step[next])
        if (const auto* c = std::get_if<sim::Clock>(&e.payload)) {
          clock = *c;
          return true;
        }
      for (const auto& p : rx.problems)
        if (p.find("Clock") != std::string::npos) world_problem = p;
      return !world_problem.empty();
    };
    bool got = false;
    if (next == 0) {
      // Our writer matching the world's reader does not mean the world's reader has matched us
      // yet; a volatile reader drops what came before its own match. So the ready announcement
      // is repeated until the world answers with Clock{0} (the world counts each member once).
      const auto until =
          std::chrono::steady_clock::now() + std::chrono::duration<double>(clock_timeout);
      while (!got && !g_stop && std::chrono::steady_clock::now() < until) {
        got = tr->Wait(has_clock, kReadyRepeat, &g_stop);
        if (!got) {
          ready.wall_ns = sim::WallNanos();
          tr->Publish(ready);
        }
      }
    } else {
      got = tr->Wait(has_clock, clock_timeout, &g_stop);
    }
    if (g_stop) return 130;
    if (!got || !world_problem.empty())
      return Fail(self,
                  "the world stopped answering before step " + std::to_string(next) + " (" +
                      (world_problem.empty() ? "no Clock" : world_problem) + ")",
                  1);
    std::vector<sim::Envelope> inbox;
    if (next > 0) {
      std::string short_of;
      const bool complete =
          clock.free_running || tr->Wait(
                                    [&](Received& rx) {
                                      short_of.clear();
                                      for (int t = 0; t < sim::kTopicCount; ++t)
                                        if (host.Subscribes(static_cast<sim::Topic>(t)) &&
                                            rx.counts[next - 1][t] < clock.expected[t])
                                          short_of += std::string(" ") +
                                                      sim::TopicName(static_cast<sim::Topic>(t)) +
                                                      " " + std::to_string(rx.counts[next - 1][t]) +
                                                      "/" + std::to_string(clock.expected[t]);
                                      return short_of.empty();
                                    },
                                    spec.runtime.step_timeout, &g_stop);
      if (g_stop) return 130;
      if (!complete)
        return Fail(self,
                    "samples of step " + std::to_string(next - 1) + " missing after " +
                        std::to_string(spec.runtime.step_timeout) + " s:" + short_of,
                    1);
      tr->With([&](Received& rx) {
        inbox = clock.free_running ? TakeUpTo(rx, next - 1, host) : TakeStep(rx, next - 1, host);
      });
    }
    const sim::StepContext ctx{next, clock.time, spec.runtime.step, clock.final, clock.end_reason};
    const auto out = host.Step(ctx, inbox);
    PublishAll(*tr, host, out);
    if (clock.final) {
      // Give the final StepDone time to be acknowledged by the world. Readers of processes that
      // already left (the logger closes the file at the final Clock) never acknowledge: a longer
      // wait only runs into their lease, about 3 s per process set.
      tr->Flush(1.0);
      return 0;
    }
  }
}

}  // namespace vigil::ddsbus
