// A mobile agent written only against the IDL-generated types (tools/external_agent_example) takes
// the place of agent/2 in a central process set and is commanded by the planner.
#include <gtest/gtest.h>

#include <signal.h>

#include <chrono>
#include <set>
#include <thread>

#include "services/io/recording.h"
#include "tests/dds/set_support.h"
#include "tests/support/test_support.h"
#include "tools/common/run_summary.h"

namespace vigil {
namespace {

// Plain (--insecure), and secure with the agent's own certificate from `vigil security init
// --external agent/2` (docs/protocol.md, "Secure sets").
class ExternalAgent : public ::testing::TestWithParam<bool> {};

TEST_P(ExternalAgent, JoinsACentralSetAsAgent2AndVisitsWhereThePlannerSendsIt) {
  const bool secure = GetParam();
  test::ScratchDir dir("dds-external");
  const std::string profile = test::SourcePath("deploy/profiles/vigil.xml");
  // Secure: the shipped scenario in 7 processes (fewer handshakes, see set_support.h).
  const std::string scenario =
      secure ? test::PackedScenario(dir) : test::SourcePath("sim/scenarios/visitation-team.json");
  const std::string domain = secure ? "147" : "127";
  std::string security = " --insecure", agent_security;
  if (secure) {
    const auto init = test::RunVigil(
        {"security", "init", dir.File("sec"), "--scenario", scenario, "--external", "agent/2"});
    ASSERT_EQ(init.exit_code, 0) << init.err;
    security = " --secure " + dir.File("sec");
    agent_security = " --security " + dir.File("sec/external/agent_2");
  }
  // A secure start-up that Fast DDS 2.9.1 leaves with a pair unauthenticated (the world then
  // names who never joined) is tried again, as the secure-set tests do (set_support.h).
  for (int attempt = 0; attempt < (secure ? 3 : 1); ++attempt) {
    const auto bg = test::RunShell(
        "{ " + std::string(VIGIL_CLI) + " launch " + scenario + " --variant central --domain " +
        domain + " --mission-time 30 --discovery-timeout 90" + security +
        " --external agent/2 --out " + dir.File("run") + " --profile " + profile + " > " +
        dir.File("launch.out") + " 2> " + dir.File("launch.err") + "; echo $? > " +
        dir.File("launch.rc") + "; } & echo $!");
    const int launcher = std::stoi(bg.out);
    const auto agent =
        test::RunShell(std::string(VIGIL_BINARY_DIR) +
                       "/tools/external_agent_example/vigil_external_agent --id 2 --domain " +
                       domain + " --profile " + profile + agent_security + " --timeout 120");
    for (int i = 0; i < 600 && kill(launcher, 0) == 0; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    ASSERT_NE(kill(launcher, 0), 0) << "vigil launch did not finish";
    const auto err = test::ReadTextFile(dir.File("launch.err"));
    if (attempt + 1 < (secure ? 3 : 1) &&
        err.find("not every participant joined") != std::string::npos) {
      std::cerr << "secure start-up failed; retrying:\n" << err << "\n";
      continue;
    }
    EXPECT_EQ(agent.exit_code, 0) << agent.err;
    EXPECT_EQ(test::ReadTextFile(dir.File("launch.rc")), "0\n") << err;
    break;
  }
  const auto rec = io::ReadRecording(dir.File("run/run.vrec"));
  ASSERT_TRUE(rec.has_end);
  EXPECT_EQ(rec.end.reason(), "completed");
  std::set<std::int32_t> visited_by_2;
  std::size_t commands_to_2 = 0;
  for (const auto& r : rec.records) {
    if (r.has_agent_command() && r.agent_command().agent() == 2) ++commands_to_2;
    if (r.has_sensor_query() && r.sensor_query().agent() == 2)
      visited_by_2.insert(r.sensor_query().stationary());
  }
  EXPECT_GT(commands_to_2, 2u);
  EXPECT_GT(visited_by_2.size(), 1u);
  const auto spec = runsum::SpecOfRecording(rec, dir.File("run/run.vrec"));
  const auto m = runsum::MetricsOfRecording(rec, spec);
  EXPECT_TRUE(m.AllVisited());
  EXPECT_EQ(m.missed_deadlines, 0u);
}

// Alone on a domain it gives up after --timeout with a message and exit 1, and leaves cleanly
// (a participant left to static destructors used to end it with a segmentation fault).
TEST(ExternalAgentAlone, GivesUpAfterItsTimeoutNamingWhatIsMissing) {
  const auto agent = test::RunShell(
      std::string(VIGIL_BINARY_DIR) +
      "/tools/external_agent_example/vigil_external_agent --id 2 --domain 148 --timeout 1 "
      "--profile " +
      test::SourcePath("deploy/profiles/vigil.xml"));
  EXPECT_EQ(agent.exit_code, 1) << agent.err;
  EXPECT_NE(agent.err.find("agent/2: no MissionConfig on domain 148 within 1 s"), std::string::npos)
      << agent.err;
}

INSTANTIATE_TEST_SUITE_P(Sets, ExternalAgent, ::testing::Values(false, true),
                         [](const auto& p) { return p.param ? "Secure" : "Plain"; });

}  // namespace
}  // namespace vigil
