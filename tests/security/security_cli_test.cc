// `vigil security init|check|issue`, run as a user runs it.
#include <gtest/gtest.h>

#include <set>

#include "services/security/security_check.h"
#include "sim/process_plan.h"
#include "tests/security/security_fixture.h"

namespace vigil {
namespace {

namespace fs = std::filesystem;

std::set<std::string> Entries(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.insert(e.path().filename().string());
  return out;
}

TEST(SecurityCli, InitMakesEveryPlanIdentityPlusLauncherAndObserver) {
  test::ScratchDir scratch("security-cli");
  const std::string dir = scratch.File("sec");
  const auto r = test::RunVigil({"security", "init", dir, "--scenario", test::TeamScenario(),
                                 "--external", "agent/2", "--external=observer/me,planner"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto plan = sim::PlanProcesses(convert::LoadMissionSpec(test::TeamScenario()));
  ASSERT_EQ(plan.size(), 11u);
  std::set<std::string> expected{"launcher", "observer", "observer_me"};
  for (const auto& p : plan) expected.insert(security::DirNameOf(p.name));
  EXPECT_EQ(Entries(dir + "/participants"), expected);
  EXPECT_EQ(Entries(dir + "/external"),
            (std::set<std::string>{"agent_2", "observer_me", "planner"}));
  EXPECT_NE(r.out.find("14 identities"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(dir + "/external/agent_2/"), std::string::npos) << r.out;
  for (const auto& p : plan) {
    const auto c = test::RunVigil({"security", "check", dir, p.name});
    EXPECT_EQ(c.exit_code, 0) << p.name << ": " << c.out << c.err;
    EXPECT_EQ(c.out, "ok\n");
  }
  const auto bundle =
      test::RunVigil({"security", "check", dir + "/external/observer_me", "observer/me"});
  EXPECT_EQ(bundle.exit_code, 0) << bundle.out << bundle.err;
  // The extra observer has the observer's grant: it subscribes to everything, publishes nothing.
  const std::string perms = test::ReadTextFile(dir + "/participants/observer_me/permissions.xml");
  EXPECT_EQ(perms.find("<publish>"), std::string::npos);
  for (const auto& t : test::GrantOf("observer").subscribe)
    EXPECT_NE(perms.find("<topic>" + t + "</topic>"), std::string::npos) << t;
}

TEST(SecurityCli, CheckNamesTheFileAndExitsTwo) {
  test::ScratchDir scratch("security-cli-check");
  const std::string dir = test::CopyOf(test::TeamSecurityDir(), scratch);
  fs::remove(dir + "/participants/world/key.pem");
  const auto r = test::RunVigil({"security", "check", dir, "world"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find(dir + "/participants/world/key.pem: missing or unreadable"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(test::RunVigil({"security", "check", dir, "agent/1", "--domain", "232"}).out, "ok\n");
  EXPECT_EQ(test::RunVigil({"security", "check", dir, "agent/1", "--domain", "233"}).exit_code, 2);
  const auto wrong = test::RunVigil({"security", "check", dir, "agent/7"});
  EXPECT_EQ(wrong.exit_code, 2);
  EXPECT_EQ(test::RunVigil({"security", "check", dir}).exit_code, 2);
}

TEST(SecurityCli, IssueRotatesOneParticipant) {
  test::ScratchDir scratch("security-cli-issue");
  const std::string dir = test::CopyOf(test::TeamSecurityDir(), scratch);
  const std::string before = test::ReadTextFile(dir + "/participants/agent_1/cert.pem");
  const auto r = test::RunVigil({"security", "issue", dir, "agent/1", "--scenario",
                                 test::TeamScenario(), "--valid-days", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(test::ReadTextFile(dir + "/participants/agent_1/cert.pem"), before);
  EXPECT_EQ(test::RunVigil({"security", "check", dir, "agent/1"}).out, "ok\n");
  const auto bad =
      test::RunVigil({"security", "issue", dir, "agent/9", "--scenario", test::TeamScenario()});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("agent/9"), std::string::npos) << bad.err;
}

TEST(SecurityCli, BadInputExitsTwoAndWritesNothing) {
  test::ScratchDir scratch("security-cli-bad");
  const std::string dir = scratch.File("sec");
  const std::string s = test::TeamScenario();
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"security", "init", dir}, "--scenario is required"},
      {{"security", "init", dir, "--scenario", scratch.File("none.json")}, "none.json"},
      {{"security", "init", dir, "--scenario", s, "--external", "agent/9"}, "agent/9"},
      {{"security", "init", dir, "--scenario", s, "--external", "observer/*"}, "observer/*"},
      {{"security", "init", dir, "--scenario", s, "--external", "launcher"}, "launcher"},
      {{"security", "init", dir, "--scenario", s, "--external"}, "--external needs a value"},
      {{"security", "init", dir, "--scenario", s, "--valid-days", "0"}, "--valid-days"},
      {{"security", "init", dir, "--scenario", s, "--valid-days", "x"}, "--valid-days"},
      {{"security", "init", dir, "--scenario", s, "--domains", "5-3"}, "--domains"},
      {{"security", "init", dir, "--scenario", s, "--domains", "0-300"}, "--domains"},
      {{"security", "init", dir, "extra", "--scenario", s}, "init takes DIR only"},
      {{"security", "rotate", dir}, "unknown action"},
      {{"security", "check", dir, "world", "--external", "agent/2"}, "init only"},
      {{"security", "init"}, "missing argument DIR"},
  };
  for (const auto& [args, says] : cases) {
    const auto r = test::RunVigil(args);
    EXPECT_EQ(r.exit_code, 2) << args.back() << ": " << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << "'" << says << "' not in: " << r.err;
    EXPECT_TRUE(fs::is_empty(scratch.path())) << args.back();
  }
  fs::create_directories(dir);
  test::WriteTextFile(dir + "/mine.txt", "keep");
  const auto exists = test::RunVigil({"security", "init", dir, "--scenario", s});
  EXPECT_EQ(exists.exit_code, 2);
  EXPECT_NE(exists.err.find("not empty"), std::string::npos) << exists.err;
  EXPECT_EQ(Entries(dir), std::set<std::string>{"mine.txt"});
  EXPECT_EQ(Entries(scratch.path()), std::set<std::string>{"sec"});
  const auto forced = test::RunVigil({"security", "init", dir, "--scenario", s, "--force"});
  EXPECT_EQ(forced.exit_code, 0) << forced.err;
  EXPECT_FALSE(fs::exists(dir + "/mine.txt"));
  EXPECT_EQ(Entries(scratch.path()), std::set<std::string>{"sec"});
}

}  // namespace
}  // namespace vigil
