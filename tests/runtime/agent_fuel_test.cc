// The agent model's floor: fuel never goes below 0 (an agent that runs dry, in flight or waiting
// away from the base, is out of fuel where it is, and the world records it), and commands naming
// a node that does not exist are refused, not flown.
#include <gtest/gtest.h>

#include <vector>

#include "services/convert/runtime_convert.h"
#include "sim/components/agent.h"
#include "sim/components/world.h"
#include "sim/mission.h"
#include "sim/run_metrics.h"
#include "tests/support/test_support.h"

namespace vigil {
namespace {

sim::MissionSpec TeamSpec() {
  auto spec = convert::LoadMissionSpec(test::SourcePath("sim/scenarios/visitation-team.json"));
  spec.runtime.variant = sim::Variant::kCentral;
  return spec;
}

/// Steps one agent alone, feeding it `commands[step]` (if any); returns its state after each step.
std::vector<sim::AgentState> Fly(
    const sim::MissionSpec& spec,
    const std::vector<std::pair<std::uint64_t, std::int32_t>>& commands, std::uint64_t steps) {
  sim::AgentComponent agent(spec, *sim::FindMission(spec.runtime.mission), 1);
  std::vector<sim::AgentState> states;
  for (std::uint64_t k = 0; k < steps; ++k) {
    std::vector<sim::Envelope> inbox;
    for (const auto& [at, node] : commands) {
      if (at != k) continue;
      sim::Envelope e;
      e.step = k;
      e.payload = sim::AgentCommand{1, node, 0};
      inbox.push_back(e);
    }
    sim::Outbox out;
    const sim::StepContext ctx{k, static_cast<double>(k) * spec.runtime.step, spec.runtime.step,
                               false, ""};
    agent.Step(ctx, inbox, out);
    for (const auto& p : out.items())
      if (const auto* s = std::get_if<sim::AgentState>(&p)) states.push_back(*s);
  }
  return states;
}

TEST(AgentFuel, WaitingAwayFromTheBaseRunsDryAtZeroNotBelow) {
  const auto spec = TeamSpec();  // tank 40, burn 1 per unit time, speed 10
  // To s1 (50 units away: 5 time units), then no more commands: it waits there and burns.
  const auto states = Fly(spec, {{1, 1}}, 600);
  bool dry = false;
  std::size_t dry_at = 0;
  for (std::size_t k = 0; k < states.size(); ++k) {
    ASSERT_GE(states[k].fuel, 0.0) << "fuel below 0 at step " << k;
    if (states[k].out_of_fuel && !dry) dry = true, dry_at = k;
    if (dry) {
      EXPECT_TRUE(states[k].out_of_fuel) << "out of fuel is final, step " << k;
      EXPECT_EQ(states[k].fuel, 0.0);
      EXPECT_EQ(states[k].x, states[dry_at].x) << "a dry agent stays where it is";
    }
  }
  ASSERT_TRUE(dry) << "40 units of fuel cannot last 60 time units";
  EXPECT_NEAR(states.back().fuel_used, 40.0, 1e-9) << "it burns what it had, no more";
  EXPECT_NEAR(static_cast<double>(dry_at) * spec.runtime.step, 40.0, 0.25);
}

TEST(AgentFuel, TheWorldRecordsTheEventAndTheMetricsCountIt) {
  const auto spec = TeamSpec();
  const auto states = Fly(spec, {{1, 1}}, 600);
  sim::WorldComponent world(spec, *sim::FindMission(spec.runtime.mission));
  sim::MetricsAccumulator metrics(spec);
  int events = 0;
  for (std::size_t k = 0; k < states.size(); ++k) {
    sim::Envelope e;
    e.step = k + 1;
    e.time = static_cast<double>(k) * spec.runtime.step;
    e.payload = states[k];
    metrics.Add(e);
    sim::Outbox out;
    const sim::StepContext ctx{k + 1, static_cast<double>(k + 1) * spec.runtime.step,
                               spec.runtime.step, false, ""};
    world.Step(ctx, std::vector<sim::Envelope>{e}, out);
    for (const auto& p : out.items()) {
      const auto* ev = std::get_if<sim::MissionEvent>(&p);
      if (ev != nullptr && ev->kind == sim::EventKind::kOutOfFuel) ++events;
    }
  }
  EXPECT_EQ(events, 1);
  const auto m = metrics.Result();
  EXPECT_EQ(m.out_of_fuel, 1u);
  for (const auto& a : m.agents) EXPECT_EQ(a.out_of_fuel, a.id == 1) << "agent " << a.id;
}

TEST(AgentFuel, CommandsNamingNoNodeAreRefusedNotFlown) {
  const auto spec = TeamSpec();
  for (const std::int32_t bad : {999, -7, 7}) {
    const auto states = Fly(spec, {{1, bad}}, 20);
    for (const auto& s : states) {
      EXPECT_EQ(s.destination, sim::kNoNode) << "command to " << bad << " was taken";
      EXPECT_EQ(s.at, sim::kBaseNode) << "the agent left for " << bad;
      EXPECT_TRUE(s.needs_command) << "the agent still waits for a valid command";
      EXPECT_EQ(s.distance, 0.0);
    }
  }
  // A valid command after a refused one is flown.
  const auto states = Fly(spec, {{1, 999}, {2, 3}}, 20);
  EXPECT_GT(states.back().distance, 0.0);
  // The recording's commands are counted as refused by the run metrics.
  sim::MetricsAccumulator metrics(spec);
  for (const std::int32_t node : {999, -7, 0, 3}) {
    sim::Envelope e;
    e.payload = sim::AgentCommand{1, node, 0};
    metrics.Add(e);
  }
  EXPECT_EQ(metrics.Result().refused_commands, 2u);
}

}  // namespace
}  // namespace vigil
