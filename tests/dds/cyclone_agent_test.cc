// Another vendor's DDS joins a set: tools/external_agent_cyclone, built on Eclipse Cyclone DDS from
// idl/dds/vigil.idl and docs/protocol.md alone, takes the place of agent/2 in a central Fast DDS
// set (docs/protocol.md, "Other DDS implementations"). Skipped when Cyclone is not installed.
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>

#include "services/io/recording.h"
#include "tests/dds/set_support.h"
#include "tests/support/test_support.h"

namespace vigil {
namespace {

constexpr int kDomain = 171;  // this test's own

TEST(CycloneAgent, FliesAgent2OfACentralSetAndTheRecordingEqualsTheInProcessRun) {
#ifndef VIGIL_CYCLONE_AGENT
  GTEST_SKIP() << "Cyclone DDS (cyclonedds-dev, cyclonedds-tools) was not found at configure time";
#else
  test::ScratchDir dir("dds-cyclone");
  const int launcher =
      test::LaunchInBackground(dir, kDomain, "30", " --variant central --external agent/2");
  // Bounds above launch's own (--discovery-timeout 90): a loaded machine is slow, never stuck.
  const auto agent = test::RunShell(std::string(VIGIL_CYCLONE_AGENT) + " --id 2 --domain " +
                                    std::to_string(kDomain) + " --timeout 120");
  ASSERT_EQ(test::WaitExit(launcher, 180), 0) << "vigil launch did not finish";
  EXPECT_EQ(agent.exit_code, 0) << agent.err;
  ASSERT_EQ(test::LaunchExitCode(dir), 0) << test::SetLogs(dir);

  const auto rec = io::ReadRecording(dir.File("run.vrec"));
  ASSERT_TRUE(rec.has_end);
  EXPECT_EQ(rec.end.reason(), "completed");
  // agent/2 spoke at every step the recording holds (every Clock but the final one): one
  // AgentState and one StepDone stamped with it.
  std::map<std::uint64_t, int> states, dones;
  std::set<std::uint64_t> steps;
  for (const auto& r : rec.records) {
    if (r.has_clock() && !r.clock().final()) steps.insert(r.clock().step());
    if (r.source() != "agent/2") continue;
    if (r.has_agent_state() && r.agent_state().agent() == 2) ++states[r.step()];
    if (r.has_step_done() && r.step_done().participant() == "agent/2") ++dones[r.step()];
  }
  ASSERT_EQ(steps.size(), 301u);  // 30 s at dt 0.1: steps 0..300
  EXPECT_EQ(states.size(), steps.size());
  for (const std::uint64_t k : steps) {
    EXPECT_EQ(states[k], 1) << "AgentStates of agent/2 stamped " << k;
    EXPECT_EQ(dones[k], 1) << "StepDones of agent/2 stamped " << k;
  }
  // The same samples as one process flying the whole mission (wall-clock stamps aside).
  EXPECT_TRUE(test::EqualsInProcessRun(dir.File("run.vrec"), test::kScenario,
                                       {"--variant", "central", "--mission-time", "30"}));
#endif
}

// The same agent in the pursuit mission: the planner's commands are all it needs there too.
TEST(CycloneAgent, FliesAgent2OfACentralPursuitSetAndTheRecordingEqualsTheInProcessRun) {
#ifndef VIGIL_CYCLONE_AGENT
  GTEST_SKIP() << "Cyclone DDS (cyclonedds-dev, cyclonedds-tools) was not found at configure time";
#else
  constexpr int kPursuitDomain = 168;
  const std::string scenario = "sim/scenarios/pursuit-A2.json";
  test::ScratchDir dir("dds-cyclone-pursuit");
  const int launcher = test::LaunchInBackground(dir, kPursuitDomain, "10",
                                                " --variant central --external agent/2", scenario);
  const auto agent = test::RunShell(std::string(VIGIL_CYCLONE_AGENT) + " --id 2 --domain " +
                                    std::to_string(kPursuitDomain) + " --timeout 120");
  ASSERT_EQ(test::WaitExit(launcher, 180), 0) << "vigil launch did not finish";
  EXPECT_EQ(agent.exit_code, 0) << agent.err;
  ASSERT_EQ(test::LaunchExitCode(dir), 0) << test::SetLogs(dir);
  std::size_t queries_of_2 = 0;
  for (const auto& r : io::ReadRecording(dir.File("run.vrec")).records)
    queries_of_2 += r.has_sensor_query() && r.sensor_query().agent() == 2;
  EXPECT_GT(queries_of_2, 1u);
  EXPECT_TRUE(test::EqualsInProcessRun(dir.File("run.vrec"), scenario,
                                       {"--variant", "central", "--mission-time", "10"}));
#endif
}

}  // namespace
}  // namespace vigil
