#include "services/dds/dds_process.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <set>
#include <thread>

#include "scenario.pb.h"
#include "services/convert/runtime_convert.h"
#include "services/dds/dds_transport.h"
#include "services/dds/endpoints.h"
#include "services/dds/join_handshake.h"
#include "services/dds/step_inbox.h"
#include "services/dds/world_members.h"
#include "services/io/input_error.h"
#include "services/io/json_message.h"
#include "services/io/recording.h"
#include "services/os/process_log.h"
#include "services/os/scoped_interrupt.h"
#include "services/security/participant_files.h"
#include "services/security/security_check.h"
#include "sim/lockstep.h"

#ifndef VIGIL_BUILD_REVISION
#define VIGIL_BUILD_REVISION "unknown"
#endif

namespace vigil::ddsbus {

namespace {

// Set by SIGINT/SIGTERM while ProcessMain's ScopedInterrupt is alive; every loop polls it.
const std::atomic<bool>& g_stop = *ScopedInterrupt::flag();

using SteadyClock = std::chrono::steady_clock;

bool Has(const std::vector<sim::Topic>& v, sim::Topic t) {
  return std::find(v.begin(), v.end(), t) != v.end();
}

std::string Joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

// Remote endpoints each of our topics must match before we announce ready (`present`: the plan
// entries taking part now, self included), by participant name: for each topic, the members that
// should read (write) it whose reader (writer) has not matched ours. An external participant is
// held only to the readers the protocol requires of it. Called under the lock.
// `expected`: ExpectedEndpoints of the plan.
std::string UnmatchedEndpoints(const DdsTransport& tr, const Received& rx, const std::string& self,
                               const std::map<std::string, Endpoints>& expected,
                               const std::set<std::string>& present) {
  const auto me = expected.find(self);
  if (me == expected.end()) return " (" + self + " is not in the plan)";
  const auto& mine = me->second;
  std::string missing;
  for (int i = 0; i < sim::kTopicCount; ++i) {
    const auto t = static_cast<sim::Topic>(i);
    for (const bool readers : {false, true}) {
      if (!Has(readers ? mine.pubs : mine.subs, t) ||
          (readers ? tr.MatchedReaders(t) : tr.MatchedWriters(t)) < 0)
        continue;
      const auto matched = rx.MatchedNames(t, readers);
      std::vector<std::string> absent;
      for (const auto& [name, e] : expected)
        if (name != self && present.count(name) && Has(readers ? e.subs : e.pubs, t) &&
            !matched.count(name))
          absent.push_back(name);
      if (!absent.empty())
        missing += std::string(" ") + sim::TopicName(t) + (readers ? " readers" : " writers") +
                   " of " + Joined(absent) + " not matched;";
    }
  }
  return missing;
}

// Logs "error: ..." (the process log names the participant) and returns the exit code.
int Fail(const std::string& what, int code) {
  spdlog::error("{}", what);
  return code;
}

void Note(const std::string& what) { spdlog::info("{}", what); }

/// Joins the domain; on failure prints why and returns the exit code (2: bad profile or
/// arguments, 1: anything else), else 0.
int OpenTransport(const ProcessOptions& o, const std::string& self,
                  std::unique_ptr<DdsTransport>* tr) {
  DdsTransport::Properties security;
  if (!o.security_dir.empty()) {
    // Our own check first: it names the file and the reason, where the plugins only log a line
    // and leave a participant that matches nobody.
    const auto files = security::FilesFor(o.security_dir, self);
    if (const auto problem = security::CheckParticipant(files, self))
      return Fail("security: " + problem->Message(), 2);
    security = security::SecurityProperties(files);
  }
  try {
    *tr = std::make_unique<DdsTransport>(o.domain, self, o.profile, o.lease, o.participant_id,
                                         security, o.peers);
  } catch (const std::invalid_argument& e) {
    return Fail(e.what(), 2);
  } catch (const std::exception& e) {
    return Fail(e.what(), 1);
  }
  return 0;
}

std::string NewRunId() {
  char hostname[64] = {0};
  gethostname(hostname, sizeof hostname - 1);
  std::string ns = std::to_string(sim::WallNanos());
  ns.insert(0, ns.size() < 19 ? 19 - ns.size() : 0, '0');
  return ns + "-" + hostname + "-" + std::to_string(getpid());
}

}  // namespace

int RunWorld(const ProcessOptions& o, std::unique_ptr<DdsTransport>* holder) {
  const std::string self = "world";
  sim::MissionSpec spec;
  std::string json;
  try {
    spec = convert::LoadMissionSpec(o.scenario, &json);
    if (!o.variant.empty() && !sim::ParseVariant(o.variant, &spec.runtime.variant))
      throw io::InputError("--variant", "", "expected central or decentralized, got " + o.variant);
    if (o.mission_time > 0) spec.runtime.mission_time = o.mission_time;
    for (const auto& text : o.faults) {
      std::string why;
      if (!sim::AddFaults(text, &spec, &why)) throw io::InputError("--fault", "", why);
    }
    if (auto e = spec.Validate()) throw io::InputError("--mission-time/--fault", *e);
  } catch (const io::InputError& e) {
    return Fail(e.what(), 2);
  }
  sim::Lockstep sched(spec);
  const auto& plan = sched.plan();
  std::vector<std::string> participants;
  for (const auto& p : plan) participants.push_back(p.name);
  auto& tr = *holder;  // the caller leaves the domain (DdsTransport::Leave)
  if (const int rc = OpenTransport(o, self, &tr)) return rc;
  sim::ProcessHost host(self, true, sim::MakeComponents(plan.front(), spec, nullptr));
  const auto ep = EndpointsOf(plan.front(), spec);
  tr->CreateEndpoints(ep.pubs, ep.subs);
  tr->CreateControl(true, true);
  tr->CreateControl(false, true, ControlChannel::kReplies);
  tr->SubscribeConfig();
  RunConfig config;
  config.run_id = o.run_id.empty() ? NewRunId() : o.run_id;
  config.scenario_json = json;
  config.variant = sim::VariantName(spec.runtime.variant);
  config.mission = spec.runtime.mission;
  config.mission_time = spec.runtime.mission_time;
  config.participants = participants;
  tr->PublishConfig(config, spec);
  WorldMembers members(sched, *tr, config.run_id, spec.runtime);

  // Discovery: every member present at the start ready (its endpoints matched) and ours matched.
  // An older run on the domain wins: this world refuses to start, the running set never notices.
  const auto expected = ExpectedEndpoints(plan, spec, o.external);
  std::set<std::string> present{self};
  for (const auto& n : sched.Active()) present.insert(n);
  std::string older;
  const bool ready = tr->Wait(
      [&](Received& rx) {
        for (const auto& [id, c] : rx.configs)
          if (id < config.run_id) older = id;
        if (!older.empty()) return true;
        // Another world on the domain whose MissionConfig has not arrived yet (and that has not
        // left): its run may be older, so do not start before knowing.
        for (const auto& w : rx.worlds) {
          if (w == tr->Origin() || rx.gone.count(w)) continue;
          if (std::none_of(rx.configs.begin(), rx.configs.end(),
                           [&](const auto& c) { return c.second.origin == w; }))
            return false;
        }
        for (const auto& m : sched.Active())
          if (!rx.ready.count(m)) return false;
        return UnmatchedEndpoints(*tr, rx, self, expected, present).empty();
      },
      o.discovery_timeout, &g_stop);
  if (!older.empty())
    return Fail("domain " + std::to_string(o.domain) + " is in use by another process set (run " +
                    older + "); this set did not start: pick another --domain",
                1);
  if (g_stop) return Fail("interrupted before the run started", 130);
  if (!ready) {
    std::vector<std::string> missing;
    std::string unmatched, incompatible;
    tr->With([&](Received& rx) {
      for (const auto& m : sched.Active())
        if (!rx.ready.count(m)) missing.push_back(m);
      unmatched = UnmatchedEndpoints(*tr, rx, self, expected, present);
      incompatible = tr->Incompatible(rx);
    });
    return Fail(
        "not every participant joined within " + PrintNumber(o.discovery_timeout) +
            " s; missing: " +
            (missing.empty() ? "(none; unmatched:" + unmatched + ")" : Joined(missing)) +
            (incompatible.empty() ? "" : "; not as the protocol requires: " + incompatible) +
            ". Start them on domain " + std::to_string(o.domain) +
            " with the same profile (or use vigil launch)",
        1);
  }
  tr->With([&](Received& rx) { members.BindAll(rx); });

  const bool free_running = o.rate_hz > 0;
  const std::uint64_t last = spec.Steps();
  std::optional<sim::EndReason> end;
  std::string failure;
  const auto start = SteadyClock::now();
  bool opened = false;
  std::uint64_t k = 0;
  std::size_t notes_at_take = 0;  // vigil/Control notes in the store when the last inbox was taken
  const Accept accept = [&](const sim::Envelope& e) { return members.Accepts(e); };
  SteadyClock::time_point opened_at{}, logger_missing_since{};
  const auto publish_clock = [&](const sim::Clock& clock) {
    sim::Clock stamped = clock;
    stamped.free_running = free_running;
    tr->Publish(host.StampClock(stamped));
  };
  // The world's own step in the open step `clock`, on the inbox of the step before.
  const auto world_step = [&](const sim::Clock& clock, const std::vector<sim::Envelope>& inbox) {
    sched.ObserveInbox(inbox);
    const auto out = host.Step(ContextOf(clock, spec), inbox);
    PublishAll(*tr, host, out);
    sched.AddWorldOutputs(out);
  };
  // The steady state's step boundary (listener_steps.h), taken by the listener thread that
  // stores the last StepDone: every active member reported, no loss, join, crash or end is due.
  // It opens the next step, publishes its Clock and, when the inbox that Clock announces is in,
  // takes the world's step; otherwise it hands that step over to the loop below (`handed`).
  std::optional<sim::Clock> handed;
  const StepOffer<Received> steady = [&](Received& rx) -> std::function<void()> {
    if (handed || g_stop || k + 1 > last || members.Absorb(rx, k) || !sched.Complete() ||
        !sched.JoinsDue().empty() || !sched.JoinRequests().empty() ||
        !sched.CrashesAt(k + 1).empty())
      return {};
    return [&] {
      const sim::Clock clock = sched.OpenStep(std::nullopt);
      k = clock.step;
      opened_at = SteadyClock::now();
      logger_missing_since = {};
      publish_clock(clock);
      std::vector<sim::Envelope> inbox;
      bool complete = false;
      tr->With([&](Received& rx2) {
        complete = ShortOf(rx2, k - 1, host, clock, accept).empty();
        if (!complete) return;
        inbox = TakeUpTo(rx2, k - 1, host, &clock, accept);
        notes_at_take = rx2.notes.size();
      });
      if (complete)
        world_step(clock, inbox);
      else
        handed = clock;
    };
  };
  // The world's step of the open step `clock` on the lock-step thread: waits for its inbox.
  const auto step_here = [&](const sim::Clock& clock) {
    std::vector<sim::Envelope> inbox;
    if (clock.step > 0) {
      if (!free_running) {
        bool timed_out = false;
        WaitForStep(*tr, clock.step - 1, host, clock, accept, spec.runtime.step_timeout,
                    notes_at_take, &timed_out, &g_stop);
      }
      tr->With([&](Received& rx) {
        inbox = TakeUpTo(rx, clock.step - 1, host, free_running ? nullptr : &clock, accept);
        notes_at_take = rx.notes.size();
      });
    }
    world_step(clock, inbox);
  };
  for (;;) {
    // Scheduled joins: hold the boundary until each is back (vigil launch starts it).
    // The launcher restarts the process when it sees the Clock before; the "awaited" note
    // (repeated) tells it too, should it have missed that Clock.
    for (const auto& n : sched.JoinsDue()) {
      bool back = false;
      const auto since = SteadyClock::now();
      while (!back && !g_stop && SecondsSince(since) < o.discovery_timeout) {
        tr->PublishControl(ControlNote{config.run_id, n, kAwaitedEvent,
                                       std::to_string(opened ? k + 1 : 0), "", 0});
        tr->Wait(
            [&](Received& rx) {
              back = members.Returned(rx, n);
              if (back) members.Bind(n, rx.ready.at(n));
              return back;
            },
            std::min(1.0, std::max(0.0, o.discovery_timeout - SecondsSince(since))), &g_stop);
      }
      if (back)
        sched.RequestJoin(n);
      else if (!g_stop)
        Note(n + " was scheduled to join at step " + std::to_string(opened ? k + 1 : 0) +
             " but did not announce itself within " + PrintNumber(o.discovery_timeout) +
             " s; the run goes on without it");
    }
    if (g_stop && !end) end = sim::EndReason::kInterrupted;
    if (opened && k + 1 > last && !end) end = sim::EndReason::kCompleted;
    if (!end)
      AdmitJoiners(
          *tr, sched, [&](const std::string& n) { return members.OriginOf(n); }, config.run_id,
          spec.runtime.step_timeout, expected, o.external, &g_stop);
    const sim::Clock clock = sched.OpenStep(end);
    k = clock.step;
    opened = true;
    for (const auto& n : sched.CrashesNow()) members.Crashed(n);
    publish_clock(clock);
    if (clock.final) break;
    step_here(clock);
    if (free_running) {
      std::this_thread::sleep_until(
          start + std::chrono::duration<double>(static_cast<double>(k + 1) / o.rate_hz));
      continue;
    }
    // Every active member's StepDone{k}; losses are decided here, by the scheduler's rule. While
    // nothing but StepDones happens, the listener threads take the step boundaries (`steady`).
    opened_at = SteadyClock::now();
    logger_missing_since = {};
    for (;;) {
      bool complete = false;
      tr->Wait(
          [&](Received& rx) {
            if (handed) return true;
            const bool losses = members.Absorb(rx, k);
            complete = sched.Complete();
            return complete || losses;
          },
          0.05, &g_stop, &steady);
      if (handed) {
        const sim::Clock open = *std::exchange(handed, std::nullopt);
        step_here(open);
        continue;
      }
      members.ApplyLosses();
      complete = sched.Complete();
      if (complete || g_stop) break;
      members.Timeouts(SecondsSince(opened_at));
      if (sched.LoggerMissing()) {
        if (logger_missing_since == SteadyClock::time_point{})
          logger_missing_since = SteadyClock::now();
        if (SecondsSince(logger_missing_since) > spec.runtime.logger_grace) {
          end = sim::EndReason::kLoggerLost;
          failure = "no logger came back within runtime.logger_grace = " +
                    PrintNumber(spec.runtime.logger_grace) + " s";
          break;
        }
      } else {
        logger_missing_since = {};
      }
    }
    if (g_stop && !end) end = sim::EndReason::kInterrupted;
  }
  const double loop_wall = SecondsSince(start);
  // Final: wait for the members still active to consume the last step (the logger closes the file).
  auto active = sched.Active();
  if (sched.LoggerMissing())
    active.erase(std::remove(active.begin(), active.end(), "logger"), active.end());
  const bool all_final = tr->Wait(
      [&](Received& rx) {
        std::set<std::string> done;
        if (const auto it = rx.by_step.find(k); it != rx.by_step.end())
          for (const auto& e : it->second)
            if (const auto* d = std::get_if<sim::StepDone>(&e.payload); d && members.Accepts(e))
              done.insert(d->participant);
        for (const auto& n : active)
          if (!done.count(n)) return false;
        return true;
      },
      10.0);
  // A member's final StepDone means it consumed the final Clock and everything before it, so
  // nothing of ours is still in flight. Waiting for acknowledgements then only waits for readers
  // of members that already left (until their lease expires): about 3 s per run for nothing.
  if (!all_final) tr->Flush(2.0);
  const double wall = SecondsSince(start);
  spdlog::info(
      "{} after {} steps in {:.6g} s ({:.6g} steps/s), then {:.3g} s for the last "
      "StepDones and acknowledgements",
      sim::EndReasonText(end.value_or(sim::EndReason::kCompleted)), k, loop_wall,
      static_cast<double>(k) / std::max(loop_wall, 1e-9), wall - loop_wall);
  for (const auto& l : sched.LossLog()) spdlog::info("lost {}", l);
  if (end == sim::EndReason::kCompleted) return 0;
  if (end == sim::EndReason::kInterrupted) return 130;
  return Fail(std::string(sim::EndReasonText(*end)) + ": " + failure, 1);
}

sim::MissionSpec SpecOfConfig(const RunConfig& config) {
  pb::Scenario sc;
  io::ParseJsonMessage(config.scenario_json, "MissionConfig.scenario_json", &sc);
  sc.mutable_runtime()->set_variant(config.variant);
  sc.mutable_runtime()->set_mission_time(config.mission_time);
  sc.mutable_runtime()->clear_faults();  // the world applies the schedule; members need none
  return convert::ToMissionSpec(sc, "MissionConfig.scenario_json");
}

int RunMember(sim::Role role, const std::vector<std::uint32_t>& ids, const ProcessOptions& o,
              std::unique_ptr<DdsTransport>* holder) {
  const std::string self = sim::ParticipantName(role, ids);
  auto& tr = *holder;  // the caller leaves the domain (DdsTransport::Leave)
  if (const int rc = OpenTransport(o, self, &tr)) return rc;
  tr->SubscribeConfig();
  // Our run's configuration: the one vigil launch named, or else the oldest one on the domain.
  RunConfig config;
  const bool got_config = tr->Wait(
      [&](Received& rx) {
        if (!o.run_id.empty()) {
          const auto it = rx.configs.find(o.run_id);
          if (it == rx.configs.end()) return false;
          config = it->second;
          return true;
        }
        if (rx.configs.empty()) return false;
        config = rx.configs.begin()->second;
        return true;
      },
      o.discovery_timeout, &g_stop);
  if (!got_config) {
    if (g_stop) return 130;
    return Fail(
        "no world announced " + (o.run_id.empty() ? "a mission" : "run " + o.run_id) +
            " on domain " + std::to_string(o.domain) + " within " +
            PrintNumber(o.discovery_timeout) +
            " s: start vigil-world with the same --domain and profile (or use vigil launch)",
        1);
  }
  if (config.protocol_version != kProtocolVersion)
    return Fail("the world speaks protocol version " + std::to_string(config.protocol_version) +
                    ", this process version " + std::to_string(kProtocolVersion) +
                    ": run processes of one build",
                2);
  const std::string world_origin = config.origin;
  sim::MissionSpec spec;
  try {
    spec = SpecOfConfig(config);
  } catch (const io::InputError& e) {
    return Fail(e.what(), 2);
  }
  const auto plan = sim::PlanProcesses(spec);
  const auto me = std::find_if(plan.begin(), plan.end(),
                               [&](const sim::ProcessSpec& p) { return p.name == self; });
  if (me == plan.end()) {
    std::vector<std::string> names;
    for (const auto& p : plan) names.push_back(p.name);
    return Fail("this run has no process named " + self + " (its processes: " + Joined(names) + ")",
                2);
  }
  std::unique_ptr<io::RecordingWriter> writer;
  std::uint64_t resume_from = 0;  // a resumed logger: the first step it records
  if (role == sim::Role::kLogger) {
    try {
      if (o.resume) {
        writer = io::RecordingWriter::Resume(o.out, &resume_from);
        Note("resuming " + o.out + " after step " +
             (resume_from == 0 ? std::string("(none)") : std::to_string(resume_from - 1)));
      } else {
        writer = std::make_unique<io::RecordingWriter>(
            o.out, io::MakeRecordingHeader(spec, config.scenario_json, "dds", config.participants,
                                           VIGIL_BUILD_REVISION));
      }
    } catch (const std::exception& e) {
      return Fail(e.what(), 1);
    }
    tr->SetReaderProfile("vigil_logger_reader");
    // The writers' kept samples of steps already on disk are not wanted.
    tr->With([&](Received& rx) { rx.floor = resume_from; });
  }
  sim::ProcessHost host(self, false, sim::MakeComponents(*me, spec, writer.get()));
  const auto ep = EndpointsOf(*me, spec);
  const auto expected = ExpectedEndpoints(plan, spec, o.external);
  // A topic we write and read (an agent's AgentState): read only the other writers' partitions.
  for (const auto t : ep.subs)
    if (Has(ep.pubs, t)) {
      std::vector<std::string> others;
      for (const auto& [name, e] : expected)
        if (name != self && Has(e.pubs, t)) others.push_back(name);
      tr->ReadOnlyFrom(t, others);
    }
  tr->CreateEndpoints(ep.pubs, ep.subs);
  tr->CreateControl(false, true);                            // losses and joins
  tr->CreateControl(true, false, ControlChannel::kReplies);  // join answers (join_handshake.h)
  // A member of the start waits for every participant of the plan. A joiner finds only the
  // members still in the run, so it waits for the world alone; the world's join handshake then
  // holds the step that admits it until it and every active member have matched each other. A
  // resumed logger reads transient-local: what it misses while matching, writers keep for it.
  std::set<std::string> present{self, "world"};
  if (!o.join)
    for (const auto& p : plan) present.insert(p.name);
  // A world that gave up waiting for the set leaves: then this wait is over too, and what is
  // still unmatched is told without the world's endpoints (they went with it).
  std::string world_left;
  std::set<std::string> others = present;
  others.erase("world");
  if (!tr->Wait(
          [&](Received& rx) {
            if (const auto g = rx.gone.find(world_origin); g != rx.gone.end()) {
              world_left = g->second;
              return true;
            }
            return UnmatchedEndpoints(*tr, rx, self, expected, present).empty();
          },
          o.resume ? 2.0 : o.discovery_timeout, &g_stop) ||
      !world_left.empty()) {
    if (g_stop) return 130;
    std::string unmatched, incompatible;
    tr->With([&](Received& rx) {
      unmatched =
          UnmatchedEndpoints(*tr, rx, self, expected, world_left.empty() ? present : others);
      incompatible = tr->Incompatible(rx);
    });
    if (!world_left.empty())
      return Fail("the world left (" + world_left +
                      ") before this process's endpoints matched: it gave up on the set (its log "
                      "names who was missing); unmatched here besides the world:" +
                      (unmatched.empty() ? " none" : unmatched),
                  1);
    if (!o.resume)
      return Fail("endpoints did not match within " + PrintNumber(o.discovery_timeout) +
                      " s:" + unmatched +
                      (incompatible.empty() ? " (are all processes of the run started, on the "
                                              "same domain and profile?)"
                                            : " Not as the protocol requires: " + incompatible),
                  1);
  }
  JoinAnswers answers(self, config.run_id, expected);
  sim::Envelope ready;
  ready.step = kReadyStep;
  ready.source = self;
  ready.wall_ns = sim::WallNanos();
  ready.payload = sim::StepDone{self, kReadyStep, {}};
  tr->Publish(ready);

  const Accept accept = [&](const sim::Envelope& e) {
    return e.source != "world" || e.origin == world_origin;
  };
  // The first step we take part in: Clock{0} for a member of the start, the Clock that names us
  // in `joined` for a joiner, and for a resumed logger the first step not on disk.
  std::uint64_t next = 0;
  std::size_t notes_at_take = 0;  // vigil/Control notes in the store when the last inbox was taken
  bool started = false;
  const double clock_timeout = 3 * spec.runtime.step_timeout + 10;
  // The steady state's step (listener_steps.h): our Clock is in, drops nobody of us, is not the
  // final one, and every sample it announces is in; no join answer is due and the world is
  // there. Anything else is left to the loop below. Under the transport's lock.
  std::uint64_t listener_steps = 0;
  const StepOffer<Received> steady = [&](Received& rx) -> std::function<void()> {
    if (next == 0 || rx.gone.count(world_origin) || answers.Due(*tr, rx)) return {};
    const sim::Clock* c = ClockOf(rx, next, accept);
    if (c == nullptr || c->final || c->free_running ||
        std::binary_search(c->dropped.begin(), c->dropped.end(), self) ||
        !ShortOf(rx, next - 1, host, *c, accept).empty())
      return {};
    auto ctx = ContextOf(*c, spec);
    auto inbox = TakeUpTo(rx, next - 1, host, c, accept);
    notes_at_take = rx.notes.size();
    ++next;
    ++listener_steps;
    return [&tr, &host, ctx = std::move(ctx), inbox = std::move(inbox)] {
      MemberStep(*tr, host, ctx, inbox);
    };
  };
  for (;;) {
    sim::Clock clock;
    std::string world_gone;
    bool dropped_me = false;
    const auto has_clock = [&](Received& rx) {
      if (const auto g = rx.gone.find(world_origin); g != rx.gone.end()) world_gone = g->second;
      for (auto it = rx.by_step.lower_bound(started ? next : 0); it != rx.by_step.end(); ++it) {
        for (const auto& e : it->second) {
          const auto* c = std::get_if<sim::Clock>(&e.payload);
          if (c == nullptr || !accept(e)) continue;
          if (started && std::binary_search(c->dropped.begin(), c->dropped.end(), self) &&
              c->step >= next) {
            dropped_me = true;
            clock = *c;
            return true;
          }
          const bool mine =
              started
                  ? c->step == next
                  : (o.resume
                         ? c->step == resume_from
                         : (o.join ? std::binary_search(c->joined.begin(), c->joined.end(), self)
                                   : c->step == 0));
          if (mine) {
            clock = *c;
            return true;
          }
        }
      }
      return !world_gone.empty();
    };
    // Waits up to `seconds` for our Clock (or the world's departure), answering the world's join
    // handshake meanwhile. Once started, the steps whose Clock and inbox are complete are taken
    // meanwhile by the listener thread where their last sample arrives (`steady`); `seconds` then
    // counts from the last one.
    const auto wait_for_clock = [&](double seconds) {
      auto until = SteadyClock::now() + std::chrono::duration<double>(seconds);
      for (;;) {
        bool due = false, found = false;
        const auto before = listener_steps;
        tr->Wait(
            [&](Received& rx) {
              due = answers.Due(*tr, rx);
              found = has_clock(rx);
              return due || found;
            },
            std::max(0.0, std::chrono::duration<double>(until - SteadyClock::now()).count()),
            &g_stop, started ? &steady : nullptr);
        if (listener_steps != before)
          until = SteadyClock::now() + std::chrono::duration<double>(seconds);
        if (due) answers.Send(*tr);
        if (found || g_stop || SteadyClock::now() >= until) return found;
      }
    };
    bool got = false;
    if (!started) {
      // Our writer matching the world's reader does not mean the world's reader has matched us
      // yet; a volatile reader drops what came before its own match. So the ready announcement
      // is repeated until the world answers with the Clock that admits us. The world may wait
      // up to its discovery timeout for the slowest member (a secure set's handshakes under
      // load), so the first Clock may come that much later (a dead world is noticed sooner).
      const auto until =
          SteadyClock::now() + std::chrono::duration<double>(o.discovery_timeout + clock_timeout);
      while (!got && !g_stop && SteadyClock::now() < until) {
        got = wait_for_clock(kReadyRepeat);
        if (!got) {
          ready.wall_ns = sim::WallNanos();
          tr->Publish(ready);
        }
      }
    } else {
      got = wait_for_clock(clock_timeout);
    }
    if (g_stop) return 130;
    if (dropped_me)
      return Fail("the world dropped this process from the run at step " +
                      std::to_string(clock.step - 1) + " (it was lost: paused or too slow)",
                  3);
    if (!got || (!world_gone.empty() && clock.step != next))
      return Fail("the world stopped answering before step " + std::to_string(next) + " (" +
                      (world_gone.empty() ? "no Clock" : "the world " + world_gone) + ")",
                  1);
    const bool first = !started;
    if (first) {
      next = clock.step;
      started = true;
      // A resumed logger takes up its predecessor's sequence (a logger publishes exactly its
      // StepDone each step, so its sequence is the step) at the first step not on disk: that
      // step only reports; the steps after it are recorded from the writers' kept samples.
      if (o.resume) host.SetSequence(next);
    }
    std::vector<sim::Envelope> inbox;
    const bool consume = next > 0 && !first;  // a joiner or a resumed logger consumes nothing first
    if (consume) {
      bool timed_out = false;
      const std::string short_of =
          clock.free_running
              ? ""
              : WaitForStep(*tr, next - 1, host, clock, accept, spec.runtime.step_timeout,
                            notes_at_take, &timed_out, &g_stop);
      if (g_stop) return 130;
      if (timed_out)
        return Fail("samples of step " + std::to_string(next - 1) + " missing after " +
                        PrintNumber(spec.runtime.step_timeout) + " s:" + short_of,
                    1);
    }
    tr->With([&](Received& rx) {
      if (next > 0)  // a joiner discards what came before its first step
        inbox = TakeUpTo(rx, next - 1, host, clock.free_running ? nullptr : &clock, accept);
      if (!consume) inbox.clear();
      notes_at_take = rx.notes.size();
    });
    MemberStep(*tr, host, ContextOf(clock, spec), inbox);
    if (clock.final) {
      // The launcher of a host without the world reads the verdict here when its own Clock
      // reader missed the final Clock (EndReasonInLog).
      Note(std::string(kRunEndedNote) + std::to_string(clock.step) + ": " + clock.end_reason);
      // Give the final StepDone time to be acknowledged by the world. Readers of processes that
      // already left (the logger closes the file at the final Clock) never acknowledge: a longer
      // wait only runs into their lease, about 3 s per process set.
      tr->Flush(1.0);
      return 0;
    }
    ++next;
  }
}

}  // namespace vigil::ddsbus
