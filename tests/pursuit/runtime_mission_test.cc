// The pursuit mission on the runtime's components (sim/pursuit/pursuit_runtime_mission.h), in one
// process: intruders enter, pass, are captured only under an agent and lost at the base; the
// central authority learns only from relayed queries; the run is deterministic; bad set-ups are
// refused naming the field.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "services/convert/runtime_convert.h"
#include "services/io/input_error.h"
#include "services/io/json_message.h"
#include "sim/in_process_runner.h"
#include "sim/lockstep.h"
#include "sim/pursuit/pursuit_runtime_mission.h"
#include "sim/run_metrics.h"
#include "tests/support/memory_sink.h"
#include "tests/support/test_support.h"

namespace vigil {
namespace {

using test::MemorySink;

sim::MissionSpec Spec(const std::string& scenario) {
  return convert::LoadMissionSpec(test::SourcePath("sim/scenarios/" + scenario + ".json"));
}

TEST(PursuitOnTheRuntime, IntrudersAreCapturedOnlyUnderAnAgentAndCountedLikeTheSeed) {
  const auto spec = Spec("pursuit-B2");
  EXPECT_EQ(spec.runtime.mission, "pursuit");
  EXPECT_DOUBLE_EQ(spec.runtime.mission_time, 30.0);  // the pursuit section's t_mission
  MemorySink sink;
  EXPECT_EQ(sim::RunInProcess(spec, &sink, nullptr).end_reason, "completed");
  std::map<std::uint32_t, sim::AgentState> last;  // latest state per agent
  int enter = 0, captured = 0, lost = 0;
  for (const auto& e : sink.samples) {
    if (const auto* s = std::get_if<sim::AgentState>(&e.payload)) last[s->agent] = *s;
    const auto* ev = std::get_if<sim::MissionEvent>(&e.payload);
    if (ev == nullptr || ev->kind != sim::EventKind::kMission) continue;
    if (ev->text == "intruder enter") ++enter;
    if (ev->text == "intruder lost") {
      ++lost;
      EXPECT_EQ(ev->node, sim::kBaseNode);
    }
    if (ev->text == "intruder captured") {
      ++captured;
      // The capturing agent was above that stationary agent in the states the world consumed.
      ASSERT_TRUE(last.count(ev->agent)) << "capture by unknown agent " << ev->agent;
      EXPECT_EQ(last[ev->agent].at, ev->node) << "at t = " << ev->time;
    }
  }
  EXPECT_GT(enter, 2);
  EXPECT_GT(captured, 0);
  EXPECT_LE(captured + lost, enter);
  sim::MetricsAccumulator acc(spec);
  for (const auto& e : sink.samples) acc.Add(e);
  const auto m = acc.Result();
  EXPECT_EQ(m.intruders, static_cast<std::uint32_t>(enter));
  EXPECT_EQ(m.captured, static_cast<std::uint32_t>(captured));
  EXPECT_DOUBLE_EQ(m.CaptureIndex(), static_cast<double>(captured - lost) / enter);
}

TEST(PursuitOnTheRuntime, TheSameSeedGivesTheSameRunAndAnotherSeedAnother) {
  auto spec = Spec("pursuit-A2");
  spec.runtime.mission_time = 10;
  MemorySink a, b, c;
  sim::RunInProcess(spec, &a, nullptr);
  sim::RunInProcess(spec, &b, nullptr);
  // Equal up to the wall-clock fields (command send time and latency), which are not simulated.
  auto simulated = [](sim::Payload p) {
    if (auto* s = std::get_if<sim::AgentState>(&p)) s->command_latency_ns = 0;
    if (auto* cmd = std::get_if<sim::AgentCommand>(&p)) cmd->sent_wall_ns = 0;
    return p;
  };
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i)
    ASSERT_EQ(simulated(a.samples[i].payload), simulated(b.samples[i].payload)) << "sample " << i;
  spec.seed = 2;
  sim::RunInProcess(spec, &c, nullptr);
  std::vector<double> first_a, first_c;  // pass times of the intruders
  for (const auto* s : {&a, &c})
    for (const auto& e : s->samples)
      if (const auto* ev = std::get_if<sim::MissionEvent>(&e.payload);
          ev && ev->text == "intruder pass")
        (s == &a ? first_a : first_c).push_back(ev->time);
  EXPECT_NE(first_a, first_c);
}

// Central (the planner's authority) and decentralized (a replica in every agent, each keeping its
// own command): on no step do two agents head for, or hover above, the same stationary agent.
class PursuitVariantTest : public ::testing::TestWithParam<sim::Variant> {};

TEST_P(PursuitVariantTest, NoTwoAgentsHeadForOrHoverAboveTheSameStationaryAgent) {
  for (const char* scenario : {"pursuit-B2", "pursuit-A2"}) {
    auto spec = Spec(scenario);
    spec.runtime.variant = GetParam();
    MemorySink sink;
    EXPECT_EQ(sim::RunInProcess(spec, &sink, nullptr).end_reason, "completed") << scenario;
    std::map<std::uint64_t, std::map<std::uint32_t, std::int32_t>> claims;  // step -> agent -> node
    std::set<std::int32_t> visited;
    for (const auto& e : sink.samples)
      if (const auto* s = std::get_if<sim::AgentState>(&e.payload)) {
        const std::int32_t node = s->destination != sim::kNoNode ? s->destination : s->at;
        if (node > 0) claims[e.step][s->agent] = node;
        if (s->at > 0) visited.insert(s->at);
      }
    for (const auto& [step, byagent] : claims) {
      std::set<std::int32_t> nodes;
      for (const auto& [agent, node] : byagent)
        EXPECT_TRUE(nodes.insert(node).second)
            << scenario << " step " << step << ": node " << node << " twice";
    }
    // The team does fly: more than one stationary agent is reached.
    EXPECT_GT(visited.size(), 2u) << scenario;
  }
}

INSTANTIATE_TEST_SUITE_P(Variants, PursuitVariantTest,
                         ::testing::Values(sim::Variant::kCentral, sim::Variant::kDecentralized),
                         [](const auto& p) { return std::string(sim::VariantName(p.param)); });

// Every decentralized replica makes the same calls on the same knowledge, so replicas that
// decide for the whole team agree: the agents' destinations are the ones a single authority that
// learns what the planner learns would give, step for step, whatever the agents' order.
TEST(PursuitOnTheRuntime, DecentralizedAgentsDecideLikeOneAuthorityFedWithWhatTheyShare) {
  auto spec = Spec("pursuit-B2");
  spec.runtime.variant = sim::Variant::kDecentralized;
  spec.runtime.mission_time = 15;
  MemorySink sink;
  ASSERT_EQ(sim::RunInProcess(spec, &sink, nullptr).end_reason, "completed");
  // Replay: one coordinator fed with the same inboxes as a replica (AgentState, SensorReport,
  // MissionEvent of the previous step), deciding whenever anyone waits.
  sim::PursuitRuntimeCoordinator one(spec);
  sim::KnowledgeTracker tracker(spec);
  std::map<std::uint64_t, std::vector<sim::Envelope>> by_step;
  std::map<std::uint64_t, double> times;
  for (const auto& e : sink.samples) {
    if (const auto* c = std::get_if<sim::Clock>(&e.payload)) times[c->step] = c->time;
    if (std::holds_alternative<sim::AgentState>(e.payload) ||
        std::holds_alternative<sim::SensorReport>(e.payload) ||
        std::holds_alternative<sim::MissionEvent>(e.payload))
      by_step[e.step].push_back(e);
  }
  for (auto& [step, v] : by_step) std::stable_sort(v.begin(), v.end(), sim::ConsumeOrder);
  int checked = 0;
  for (const auto& [step, time] : times) {
    if (step == 0) continue;
    tracker.Absorb(time, by_step[step - 1]);
    one.Observe(tracker.knowledge());
    const auto team = tracker.knowledge().Waiting();
    if (team.empty()) continue;
    for (const auto& c : one.Decide(tracker.knowledge(), team)) {
      // The commanded agent's state of this step heads there.
      for (const auto& e : by_step[step])
        if (const auto* s = std::get_if<sim::AgentState>(&e.payload); s && s->agent == c.agent) {
          EXPECT_EQ(s->destination, c.destination) << "step " << step << " agent " << c.agent;
          ++checked;
        }
    }
  }
  EXPECT_GT(checked, 3);
}

TEST(PursuitOnTheRuntime, AnAgentIsCommandedOnlyOnceTheAnswerToItsQueryIsRelayed) {
  const auto spec = Spec("pursuit-A2");
  sim::PursuitRuntimeCoordinator c(spec);
  sim::Knowledge k;
  k.spec = &spec;
  k.time = 2.0;
  k.last_visit.assign(spec.stationary.size(), 0.0);
  // Agent 1 reached stationary agent 4 at t = 1.95; agent 2 is in flight to 7.
  const auto at4 = spec.NodePosition(4), to7 = spec.NodePosition(7);
  k.agents[1] = sim::AgentState{1, at4.x(), at4.y(), 0.0, 4, sim::kNoNode, 1.95, true};
  k.agents[2] = sim::AgentState{2, to7.x() - 30, to7.y(), 0.0, sim::kNoNode, 7, 0.0, false};
  c.Observe(k);
  EXPECT_TRUE(c.Decide(k, {1}).empty()) << "decided before the sensor's answer was relayed";
  EXPECT_EQ(c.decisions(), 0);
  // The answer arrives (no detection): now it is commanded, not to 7 (agent 2's claim).
  k.time = 2.1;
  k.reports.push_back(sim::SensorReport{4, 1, 1.95, 1, {}});
  c.Observe(k);
  const auto cmds = c.Decide(k, {1});
  EXPECT_EQ(c.decisions(), 1);
  for (const auto& cmd : cmds) {
    EXPECT_EQ(cmd.agent, 1u);
    EXPECT_NE(cmd.destination, 7);
    EXPECT_NE(cmd.destination, sim::kNoNode);
  }
}

// The planner's loss in a central pursuit run: the agents' replicas, which only observed until
// then, decide together from the next step; the agents keep flying and never claim one node twice.
TEST(PursuitOnTheRuntime, ThePlannersLossTurnsTheAgentsToTheirReplicas) {
  auto spec = Spec("pursuit-B2");
  std::string why;
  ASSERT_TRUE(sim::AddFaults("100:planner:crash", &spec, &why)) << why;
  MemorySink sink;
  ASSERT_EQ(sim::RunInProcess(spec, &sink, nullptr).end_reason, "completed");
  std::size_t changed = 0, after = 0;
  std::map<std::uint64_t, std::map<std::uint32_t, std::int32_t>> claims;  // step -> agent -> node
  for (const auto& e : sink.samples) {
    if (const auto* ev = std::get_if<sim::MissionEvent>(&e.payload);
        ev && ev->kind == sim::EventKind::kVariantChanged) {
      ++changed;
      EXPECT_NE(ev->text.find("decentralized"), std::string::npos) << ev->text;
    }
    EXPECT_FALSE(e.source == "planner" && e.step > 100) << "the planner published at " << e.step;
    const auto* s = std::get_if<sim::AgentState>(&e.payload);
    if (s == nullptr) continue;
    // A departure after the loss: decided by the agent itself.
    if (e.step > 101 && s->destination != sim::kNoNode && s->at != sim::kNoNode) ++after;
    const std::int32_t node = s->destination != sim::kNoNode ? s->destination : s->at;
    if (node > 0) claims[e.step][s->agent] = node;
  }
  EXPECT_EQ(changed, 1u);
  EXPECT_GT(after, 5u);
  for (const auto& [step, byagent] : claims) {
    std::set<std::int32_t> nodes;
    for (const auto& [agent, node] : byagent)
      EXPECT_TRUE(nodes.insert(node).second) << "step " << step << ": node " << node << " twice";
  }
}

std::string ErrorOf(const std::string& scenario, const std::function<void(pb::Scenario&)>& edit) {
  pb::Scenario sc;
  io::LoadJsonMessage(test::SourcePath("sim/scenarios/" + scenario + ".json"), &sc);
  edit(sc);
  try {
    convert::ToMissionSpec(sc, "s.json");
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(PursuitOnTheRuntime, BadSetUpsAreRefusedNamingTheField) {
  EXPECT_EQ(ErrorOf("pursuit-A2",
                    [](pb::Scenario& s) { s.mutable_runtime()->set_variant("decentralized"); }),
            "");
  EXPECT_NE(ErrorOf("pursuit-A2", [](pb::Scenario& s) { s.clear_pursuit(); }).find("pursuit"),
            std::string::npos);
  EXPECT_NE(
      ErrorOf("pursuit-A2", [](pb::Scenario& s) { s.mutable_mobile(0)->set_start_stationary(3); })
          .find("mobile"),
      std::string::npos);
  EXPECT_EQ(ErrorOf("pursuit-A2", [](pb::Scenario&) {}), "");
}

}  // namespace
}  // namespace vigil
