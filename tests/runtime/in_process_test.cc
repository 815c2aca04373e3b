// The runtime's components in one process: the visitation-team mission in both variants, the
// lock-step invariants, determinism, and the kinematics and fuel rules of the agents.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "services/convert/runtime_convert.h"
#include "sim/in_process_runner.h"
#include "sim/process_plan.h"
#include "sim/run_metrics.h"
#include "tests/support/memory_sink.h"
#include "tests/support/test_support.h"

namespace vigil {
namespace {

using test::MemorySink;

sim::MissionSpec TeamSpec(sim::Variant v, double mission_time = 200) {
  auto spec = convert::LoadMissionSpec(test::SourcePath("sim/scenarios/visitation-team.json"));
  spec.runtime.variant = v;
  spec.runtime.mission_time = mission_time;
  return spec;
}

sim::RunMetrics Metrics(const sim::MissionSpec& spec, const MemorySink& sink) {
  sim::MetricsAccumulator acc(spec);
  for (const auto& e : sink.samples) acc.Add(e);
  return acc.Result();
}

class VariantTest : public ::testing::TestWithParam<sim::Variant> {};

TEST_P(VariantTest, TeamVisitsEveryStationaryAgentWithinItsDeadline) {
  const auto spec = TeamSpec(GetParam());
  MemorySink sink;
  const auto outcome = sim::RunInProcess(spec, &sink, nullptr);
  EXPECT_EQ(outcome.end_reason, "completed");
  EXPECT_EQ(sink.reason, "completed");
  EXPECT_EQ(outcome.steps, spec.Steps() + 1);
  const auto m = Metrics(spec, sink);
  EXPECT_TRUE(m.AllVisited());
  EXPECT_EQ(m.missed_deadlines, 0u);
  EXPECT_GT(m.worst_slack, 0.0);
  for (const auto& a : m.agents) {
    EXPECT_FALSE(a.out_of_fuel) << "agent " << a.id;
    EXPECT_GT(a.refuels, 0u) << "a 40-unit tank cannot last 200 time units: agent " << a.id;
  }
}

TEST_P(VariantTest, NoTwoAgentsClaimTheSameStationaryAgent) {
  const auto spec = TeamSpec(GetParam());
  MemorySink sink;
  sim::RunInProcess(spec, &sink, nullptr);
  std::map<std::uint64_t, std::map<std::int32_t, std::uint32_t>> claims;  // step -> node -> agent
  for (const auto& e : sink.samples) {
    const auto* s = std::get_if<sim::AgentState>(&e.payload);
    if (s == nullptr) continue;
    const std::int32_t node = s->destination != sim::kNoNode ? s->destination : s->at;
    if (node <= 0) continue;  // the base is shared
    auto [it, fresh] = claims[e.step].emplace(node, s->agent);
    EXPECT_TRUE(fresh) << "step " << e.step << ": agents " << it->second << " and " << s->agent
                       << " both claim stationary " << node;
  }
}

INSTANTIATE_TEST_SUITE_P(Variants, VariantTest,
                         ::testing::Values(sim::Variant::kCentral, sim::Variant::kDecentralized));

TEST(LockStep, ClockAnnouncesTheSamplesOfThePreviousStepAndEveryoneReportsDone) {
  const auto spec = TeamSpec(sim::Variant::kCentral, 20);
  MemorySink sink;
  sim::RunInProcess(spec, &sink, nullptr);
  std::map<std::uint64_t, sim::TopicCounts> counted;
  std::map<std::uint64_t, sim::Clock> clocks;
  for (const auto& e : sink.samples) {
    EXPECT_FALSE(std::holds_alternative<sim::StepDone>(e.payload))
        << "the logger records no StepDone (protocol 7)";
    ++counted[e.step][static_cast<int>(e.topic())];
    if (const auto* c = std::get_if<sim::Clock>(&e.payload)) clocks[e.step] = *c;
  }
  const auto plan = sim::PlanProcesses(spec);
  ASSERT_EQ(clocks.size(), spec.Steps() + 1);
  const auto done = static_cast<int>(sim::Topic::kStepDone);
  for (const auto& [step, clock] : clocks) {
    if (step == 0) continue;
    // Every recorded sample of the step before is announced, and one StepDone of every
    // participant but the world.
    auto recorded = counted[step - 1];
    recorded[done] = clock.expected[done];
    EXPECT_EQ(clock.expected, recorded) << "step " << step;
    EXPECT_EQ(clock.expected[done], plan.size() - 1)
        << "every participant but the world, step " << step - 1;
  }
}

TEST(LockStep, SameScenarioAndSeedGiveTheSameSamples) {
  for (auto v : {sim::Variant::kCentral, sim::Variant::kDecentralized}) {
    const auto spec = TeamSpec(v, 50);
    MemorySink a, b;
    sim::RunInProcess(spec, &a, nullptr);
    sim::RunInProcess(spec, &b, nullptr);
    ASSERT_EQ(a.samples.size(), b.samples.size());
    for (std::size_t i = 0; i < a.samples.size(); ++i) {
      auto x = a.samples[i], y = b.samples[i];
      x.wall_ns = y.wall_ns = 0;
      if (auto* c = std::get_if<sim::AgentCommand>(&x.payload)) c->sent_wall_ns = 0;
      if (auto* c = std::get_if<sim::AgentCommand>(&y.payload)) c->sent_wall_ns = 0;
      if (auto* s = std::get_if<sim::AgentState>(&x.payload)) s->command_latency_ns = 0;
      if (auto* s = std::get_if<sim::AgentState>(&y.payload)) s->command_latency_ns = 0;
      EXPECT_EQ(x.source, y.source);
      EXPECT_EQ(x.seq, y.seq);
      EXPECT_TRUE(x.payload == y.payload) << "sample " << i;
    }
  }
}

TEST(Agents, FlyStraightAtConstantSpeedBurnFuelAndRefuelAtTheBase) {
  const auto spec = TeamSpec(sim::Variant::kCentral, 100);
  MemorySink sink;
  sim::RunInProcess(spec, &sink, nullptr);
  std::map<std::uint32_t, sim::AgentState> last;
  for (const auto& e : sink.samples) {
    const auto* s = std::get_if<sim::AgentState>(&e.payload);
    if (s == nullptr) continue;
    const auto* m = spec.Mobile(s->agent);
    ASSERT_NE(m, nullptr);
    EXPECT_GE(s->fuel, 0.0);
    EXPECT_LE(s->fuel, m->fuel_capacity + 1e-9);
    if (last.count(s->agent)) {
      const auto& p = last[s->agent];
      const double step_len = std::hypot(s->x - p.x, s->y - p.y);
      EXPECT_LE(step_len, m->speed * spec.runtime.step + 1e-9);
      EXPECT_NEAR(s->distance - p.distance, step_len,
                  1e-6 + (s->at != sim::kNoNode ? m->speed * spec.runtime.step : 0));
      if (s->refuels > p.refuels) {
        EXPECT_EQ(s->at, sim::kBaseNode);
        EXPECT_DOUBLE_EQ(s->fuel, m->fuel_capacity);
      } else if (s->at == sim::kNoNode) {
        EXPECT_LT(s->fuel, p.fuel) << "fuel burns in flight";
      }
    }
    last[s->agent] = *s;
  }
}

TEST(World, ReportsMissedDeadlinesWhenTheScenarioIsInfeasible) {
  auto spec = TeamSpec(sim::Variant::kCentral, 40);
  for (auto& s : spec.stationary) s.deadline = 5;  // nobody can cover 6 objects 40 units apart
  MemorySink sink;
  sim::RunInProcess(spec, &sink, nullptr);
  const auto m = Metrics(spec, sink);
  EXPECT_GT(m.missed_deadlines, 0u);
  EXPECT_LT(m.worst_slack, 0.0);
}

TEST(Runner, CancellationEndsTheRunAtAStepBoundary) {
  const auto spec = TeamSpec(sim::Variant::kCentral, 50);
  MemorySink sink;
  std::atomic<bool> stop{false};
  const auto outcome = sim::RunInProcess(spec, &sink, &stop, [&](std::uint64_t k) {
    if (k == 10) stop = true;
  });
  EXPECT_EQ(outcome.end_reason, "interrupted");
  EXPECT_EQ(outcome.steps, 11u);
  EXPECT_EQ(sink.reason, "interrupted");
  EXPECT_EQ(sink.samples.back().step, 10u);
}

// A scenario that leaves runtime.sensors_per_process out is packed for its size: one process per
// stationary agent up to 8 of them, then at most 8 sensor processes (sim::kAutoSensorProcesses);
// a scenario that gives it is planned as it says.
TEST(ProcessPlan, ABigSetIsPackedUnlessTheScenarioSaysHowAndEverySensorHasOneProcess) {
  auto spec = TeamSpec(sim::Variant::kCentral);
  ASSERT_EQ(spec.runtime.sensors_per_process, 0u) << "the shipped scenario leaves it out";
  EXPECT_EQ(sim::SensorsPerProcess(spec), 1u);
  EXPECT_EQ(sim::PlanProcesses(spec).size(), 11u);
  const auto six = spec.stationary;
  spec.stationary.clear();
  for (std::uint32_t i = 0; i < 40; ++i) {
    auto s = six[i % six.size()];
    s.id = i + 1;
    spec.stationary.push_back(s);
  }
  EXPECT_EQ(sim::SensorsPerProcess(spec), 5u);
  std::set<std::uint32_t> hosted;
  int sensor_processes = 0;
  for (const auto& p : sim::PlanProcesses(spec)) {
    if (p.role != sim::Role::kSensor) continue;
    ++sensor_processes;
    EXPECT_LE(p.ids.size(), 5u) << p.name;
    for (auto id : p.ids) EXPECT_TRUE(hosted.insert(id).second) << "sensor " << id << " twice";
  }
  EXPECT_EQ(sensor_processes, 8);
  EXPECT_EQ(hosted.size(), 40u);
  spec.runtime.sensors_per_process = 1;  // the scenario fixes it: one process each
  EXPECT_EQ(sim::PlanProcesses(spec).size(), 45u);
  spec.stationary.resize(41);
  spec.stationary.back().id = 41;
  spec.runtime.sensors_per_process = 0;
  EXPECT_EQ(sim::SensorsPerProcess(spec), 6u) << "ceil(41 / 8)";
}

}  // namespace
}  // namespace vigil
