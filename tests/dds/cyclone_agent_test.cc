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
  const auto agent =
      test::RunShell((test::BinaryDir() + "/tools/external_agent_cyclone/vigil_cyclone_agent") +
                     " --id 2 --domain " + std::to_string(kDomain) + " --timeout 120");
  ASSERT_EQ(test::WaitExit(launcher, 180), 0) << "vigil launch did not finish";
  EXPECT_EQ(agent.exit_code, 0) << agent.err;
  ASSERT_EQ(test::LaunchExitCode(dir), 0) << test::SetLogs(dir);

  const auto rec = io::ReadRecording(dir.File("run.vrec"));
  ASSERT_TRUE(rec.has_end);
  EXPECT_EQ(rec.end.reason(), "completed");
  // agent/2 spoke at every step the recording holds (every Clock but the final one): one
  // AgentState stamped with it, and the next Clock counts a StepDone of every member (agent/2's
  // among them: the world never dropped it).
  std::map<std::uint64_t, int> states;
  std::set<std::uint64_t> steps;
  for (const auto& r : rec.records) {
    if (r.has_clock()) {
      if (!r.clock().final()) steps.insert(r.clock().step());
      for (const auto& d : r.clock().dropped()) EXPECT_NE(d, "agent/2") << r.clock().step();
      if (r.clock().step() > 0) {
        EXPECT_EQ(r.clock().expected(1), 10u) << "StepDones of step " << r.clock().step() - 1;
      }
    }
    if (r.source() != "agent/2") continue;
    if (r.has_agent_state() && r.agent_state().agent() == 2) ++states[r.step()];
  }
  ASSERT_EQ(steps.size(), 301u);  // 30 s at dt 0.1: steps 0..300
  EXPECT_EQ(states.size(), steps.size());
  for (const std::uint64_t k : steps)
    EXPECT_EQ(states[k], 1) << "AgentStates of agent/2 stamped " << k;
  // The same samples as one process flying the whole mission (wall-clock stamps aside).
  EXPECT_TRUE(test::EqualsInProcessRun(dir.File("run.vrec"), test::kScenario,
                                       {"--variant", "central", "--mission-time", "30"}));
#endif
}

#ifdef VIGIL_CYCLONE_AGENT
/// Launches `scenario` (central) with agent/ID external, flies it with the Cyclone agent, checks
/// both ended well and that the recording equals the in-process run; returns the recording.
io::Recording FlyWithCyclone(const std::string& name, int domain, const std::string& scenario,
                             const std::string& id, const std::string& mission_time) {
  test::ScratchDir dir(name);
  const int launcher = test::LaunchInBackground(
      dir, domain, mission_time, " --variant central --external agent/" + id, scenario);
  const auto agent =
      test::RunShell((test::BinaryDir() + "/tools/external_agent_cyclone/vigil_cyclone_agent") +
                     " --id " + id + " --domain " + std::to_string(domain) + " --timeout 120");
  EXPECT_EQ(test::WaitExit(launcher, 180), 0) << "vigil launch did not finish";
  EXPECT_EQ(agent.exit_code, 0) << agent.err;
  EXPECT_EQ(test::LaunchExitCode(dir), 0) << test::SetLogs(dir);
  EXPECT_TRUE(test::EqualsInProcessRun(dir.File("run.vrec"), scenario,
                                       {"--variant", "central", "--mission-time", mission_time}));
  return io::ReadRecording(dir.File("run.vrec"));
}
#endif

// The same agent in the pursuit mission: the planner's commands are all it needs there too.
TEST(CycloneAgent, FliesAgent2OfACentralPursuitSetAndTheRecordingEqualsTheInProcessRun) {
#ifndef VIGIL_CYCLONE_AGENT
  GTEST_SKIP() << "Cyclone DDS (cyclonedds-dev, cyclonedds-tools) was not found at configure time";
#else
  const auto rec =
      FlyWithCyclone("dds-cyclone-pursuit", 168, "sim/scenarios/pursuit-A2.json", "2", "10");
  std::size_t queries_of_2 = 0;
  for (const auto& r : rec.records)
    queries_of_2 += r.has_sensor_query() && r.sensor_query().agent() == 2;
  EXPECT_GT(queries_of_2, 1u);
#endif
}

// And in the tours mission: the schedule's routes and the purchases at priced depots (protocol 6).
TEST(CycloneAgent, FliesTheToursScheduleAndTheRecordingEqualsTheInProcessRun) {
#ifndef VIGIL_CYCLONE_AGENT
  GTEST_SKIP() << "Cyclone DDS (cyclonedds-dev, cyclonedds-tools) was not found at configure time";
#else
  const auto rec =
      FlyWithCyclone("dds-cyclone-tours", 177, "sim/scenarios/fuel-two-prices.json", "1", "25");
  std::size_t purchases = 0;
  for (const auto& r : rec.records)
    purchases += r.has_mission_event() && r.mission_event().kind() == 8;
  EXPECT_EQ(purchases, 2u) << "at E (t = 11) and K (t = 22)";
#endif
}

}  // namespace
}  // namespace vigil
