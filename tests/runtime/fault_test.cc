// The lock-step scheduler's membership rules in one process (sim/lockstep.h): a crashed member is
// dropped with its samples of that step, the team plans without it, a restart takes up the old
// identity from the world's last view, a late member starts at its step, the planner's loss fails
// over to decentralized decisions, the logger's loss without a return ends the run, the schedule
// is validated against the plan, and a faulted run is a function of (scenario, seed, schedule).
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "services/convert/runtime_convert.h"
#include "sim/in_process_runner.h"
#include "sim/lockstep.h"
#include "sim/run_metrics.h"
#include "tests/support/memory_sink.h"
#include "tests/support/test_support.h"

namespace vigil {
namespace {

using test::MemorySink;

sim::MissionSpec Team(sim::Variant v, const std::string& faults, double mission_time = 100) {
  auto spec = convert::LoadMissionSpec(test::SourcePath("sim/scenarios/visitation-team.json"));
  spec.runtime.variant = v;
  spec.runtime.mission_time = mission_time;
  std::string why;
  EXPECT_TRUE(sim::AddFaults(faults, &spec, &why)) << why;
  EXPECT_FALSE(spec.Validate().has_value()) << spec.Validate()->ToString();
  return spec;
}

const sim::Clock* ClockOf(const MemorySink& sink, std::uint64_t step) {
  for (const auto& e : sink.samples)
    if (const auto* c = std::get_if<sim::Clock>(&e.payload); c && c->step == step) return c;
  return nullptr;
}

std::vector<const sim::MissionEvent*> EventsOf(const MemorySink& sink, sim::EventKind kind) {
  std::vector<const sim::MissionEvent*> v;
  for (const auto& e : sink.samples)
    if (const auto* m = std::get_if<sim::MissionEvent>(&e.payload); m && m->kind == kind)
      v.push_back(m);
  return v;
}

std::size_t SamplesFrom(const MemorySink& sink, const std::string& source, std::uint64_t from,
                        std::uint64_t to) {
  std::size_t n = 0;
  for (const auto& e : sink.samples) n += e.source == source && e.step >= from && e.step < to;
  return n;
}

TEST(Loss, ACrashedAgentIsDroppedAndTheOtherKeepsMonitoring) {
  const auto spec = Team(sim::Variant::kCentral, "200:agent/2:crash");
  MemorySink sink;
  const auto outcome = sim::RunInProcess(spec, &sink, nullptr);
  EXPECT_EQ(outcome.end_reason, "completed");
  ASSERT_EQ(outcome.losses.size(), 1u);
  EXPECT_NE(outcome.losses[0].find("agent/2 at step 200"), std::string::npos);
  // Clock{201} names it, and nothing of it is recorded from step 200 on.
  const auto* c = ClockOf(sink, 201);
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->dropped, std::vector<std::string>{"agent/2"});
  EXPECT_GT(SamplesFrom(sink, "agent/2", 0, 200), 0u);
  EXPECT_EQ(SamplesFrom(sink, "agent/2", 200, 100000), 0u);
  const auto lost = EventsOf(sink, sim::EventKind::kParticipantLost);
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0]->text, "agent/2");
  EXPECT_EQ(lost[0]->agent, 2u);
  // The planner releases agent/2's claim: agent/1 visits every stationary agent after the loss.
  std::set<std::int32_t> visited;
  for (const auto* v : EventsOf(sink, sim::EventKind::kVisit))
    if (v->agent == 1 && v->time > 20.1) visited.insert(v->node);
  EXPECT_EQ(visited.size(), spec.stationary.size());
}

TEST(Loss, ACrashedSensorGoesDarkAndTheRunGoesOn) {
  const auto spec = Team(sim::Variant::kDecentralized, "150:sensor/3:crash");
  MemorySink sink;
  const auto outcome = sim::RunInProcess(spec, &sink, nullptr);
  EXPECT_EQ(outcome.end_reason, "completed");
  EXPECT_EQ(SamplesFrom(sink, "sensor/3", 150, 100000), 0u);
  EXPECT_GT(SamplesFrom(sink, "agent/1", 150, 100000), 0u);
  EXPECT_EQ(EventsOf(sink, sim::EventKind::kParticipantLost).size(), 1u);
}

TEST(Failover, ThePlannersLossTurnsTheAgentsToDecentralizedDecisions) {
  const auto spec = Team(sim::Variant::kCentral, "300:planner:crash", 150);
  MemorySink sink;
  const auto outcome = sim::RunInProcess(spec, &sink, nullptr);
  EXPECT_EQ(outcome.end_reason, "completed");
  const auto changed = EventsOf(sink, sim::EventKind::kVariantChanged);
  ASSERT_EQ(changed.size(), 1u);
  EXPECT_NE(changed[0]->text.find("decentralized"), std::string::npos);
  EXPECT_DOUBLE_EQ(changed[0]->time, 30.1);  // within one step of the loss
  EXPECT_EQ(SamplesFrom(sink, "planner", 300, 100000), 0u);
  // The agents keep choosing destinations on their own, and never claim the same one.
  std::size_t departures = 0;
  for (const auto& e : sink.samples) {
    const auto* s = std::get_if<sim::AgentState>(&e.payload);
    if (s == nullptr || e.step <= 301) continue;
    departures += s->destination != sim::kNoNode && s->at != sim::kNoNode;
  }
  EXPECT_GT(departures, 5u);
  sim::MetricsAccumulator acc(spec);
  for (const auto& e : sink.samples) acc.Add(e);
  EXPECT_EQ(acc.Result().missed_deadlines, 0u);
}

TEST(Rejoin, ARestartedAgentResumesFromTheWorldsLastViewOfIt) {
  const auto spec = Team(sim::Variant::kCentral, "200:agent/2:crash,350:agent/2:restart");
  MemorySink sink;
  const auto outcome = sim::RunInProcess(spec, &sink, nullptr);
  EXPECT_EQ(outcome.end_reason, "completed");
  const auto* c = ClockOf(sink, 350);
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->joined, std::vector<std::string>{"agent/2"});
  ASSERT_EQ(c->resume.size(), 1u);
  // The world last consumed agent/2's state of step 199 (at step 200, when it crashed).
  const sim::AgentState* last = nullptr;
  for (const auto& e : sink.samples)
    if (const auto* s = std::get_if<sim::AgentState>(&e.payload);
        s && e.source == "agent/2" && e.step == 199)
      last = s;
  ASSERT_NE(last, nullptr);
  auto expect = *last;
  expect.command_latency_ns = 0;
  EXPECT_EQ(c->resume[0], expect);
  EXPECT_EQ(SamplesFrom(sink, "agent/2", 200, 350), 0u);
  EXPECT_GT(SamplesFrom(sink, "agent/2", 350, 100000), 0u);
  EXPECT_EQ(EventsOf(sink, sim::EventKind::kParticipantJoined).size(), 1u);
}

TEST(Rejoin, ALateAgentStartsAtItsStep) {
  const auto spec = Team(sim::Variant::kDecentralized, "50:agent/2:start");
  MemorySink sink;
  sim::RunInProcess(spec, &sink, nullptr);
  EXPECT_EQ(SamplesFrom(sink, "agent/2", 0, 50), 0u);
  EXPECT_GT(SamplesFrom(sink, "agent/2", 50, 100000), 0u);
  const auto* c = ClockOf(sink, 50);
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->joined, std::vector<std::string>{"agent/2"});
  EXPECT_TRUE(c->resume.empty()) << "never seen: it starts from its scenario start";
}

TEST(Logger, ALoggerThatNeverComesBackEndsTheRun) {
  const auto spec = Team(sim::Variant::kCentral, "100:logger:crash");
  MemorySink sink;
  const auto outcome = sim::RunInProcess(spec, &sink, nullptr);
  EXPECT_EQ(outcome.end_reason, "logger lost");
  EXPECT_LE(outcome.steps, 102u);
  // With a restart scheduled, the logger's loss is invisible: the recording is the unfaulted one.
  MemorySink plain, held;
  sim::RunInProcess(Team(sim::Variant::kCentral, ""), &plain, nullptr);
  sim::RunInProcess(Team(sim::Variant::kCentral, "100:logger:crash,150:logger:restart"), &held,
                    nullptr);
  ASSERT_EQ(plain.samples.size(), held.samples.size());
  for (std::size_t i = 0; i < plain.samples.size(); ++i) {
    EXPECT_EQ(plain.samples[i].source, held.samples[i].source) << i;
    EXPECT_EQ(plain.samples[i].seq, held.samples[i].seq) << i;
  }
}

TEST(Determinism, AFaultedRunIsAFunctionOfScenarioSeedAndSchedule) {
  const std::string faults = "100:agent/1:crash,140:agent/1:restart,200:sensor/4:crash";
  MemorySink a, b;
  sim::RunInProcess(Team(sim::Variant::kDecentralized, faults), &a, nullptr);
  sim::RunInProcess(Team(sim::Variant::kDecentralized, faults), &b, nullptr);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    EXPECT_EQ(a.samples[i].source, b.samples[i].source);
    EXPECT_EQ(a.samples[i].seq, b.samples[i].seq);
    EXPECT_EQ(a.samples[i].payload.index(), b.samples[i].payload.index());
  }
}

struct BadSchedule {
  std::string faults, field, words;
};

class ScheduleTest : public ::testing::TestWithParam<BadSchedule> {};

TEST_P(ScheduleTest, ABadScheduleIsRefusedNamingTheField) {
  const auto& bad = GetParam();
  test::ScratchDir dir("bad-fault");
  const auto r = test::RunVigil({"run", test::SourcePath("sim/scenarios/visitation-team.json"),
                                 "--in-process", "--quiet", "--mission-time", "10", "--fault",
                                 bad.faults, "--out", dir.path()});
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find(bad.field), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(bad.words), std::string::npos) << r.err;
}

INSTANTIATE_TEST_SUITE_P(
    Faults, ScheduleTest,
    ::testing::Values(BadSchedule{"10:agent/9:crash", "participant", "agent/2"},
                      BadSchedule{"10:world:crash", "participant", "but the world"},
                      BadSchedule{"10:agent/2:restart", "kind", "after a crash"},
                      BadSchedule{"10:agent/2:pause:30", "seconds", "step_timeout"},
                      BadSchedule{"10:planner:crash,20:planner:restart", "kind", "planner"},
                      BadSchedule{"10:agent/2:explode", "--fault", "KIND"},
                      BadSchedule{"5000:agent/2:crash", "step", "0..100"}));

}  // namespace
}  // namespace vigil
