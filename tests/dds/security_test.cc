// A secure set (DDS Security, the default of vigil launch) with real processes: it runs to the
// same recording as a plain set; an unauthenticated participant reads and forges nothing; a holder
// of agent/1's certificate cannot speak for the planner, the world or agent/2; bad security files
// stop the launch before anything starts, naming the participant and the file.
#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/dds/set_support.h"

namespace vigil::test {
namespace {

// A secure start-up can take long on a loaded machine (every pair of participants does a
// handshake): the set is the shipped scenario packed into 7 processes, and one that never reached
// step 0 is started again, up to three times in all.
CommandResult LaunchSecure(const ScratchDir& dir, int domain, const std::string& mission_time,
                           const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args{"launch",
                                PackedScenario(dir),
                                "--domain",
                                std::to_string(domain),
                                "--mission-time",
                                mission_time,
                                "--discovery-timeout",
                                "60",
                                "--out",
                                dir.path(),
                                "--profile",
                                Profile()};
  args.insert(args.end(), extra.begin(), extra.end());
  CommandResult r;
  for (int attempt = 0; attempt < 3; ++attempt) {
    r = RunVigil(args);
    if (r.exit_code == 0 || !StartupFailed(r.err)) break;
    std::cerr << "secure start-up on domain " << domain << " failed; retrying:\n" << r.err << "\n";
  }
  return r;
}

// Starts the intruder in the background; returns its pid.
int StartIntruder(const ScratchDir& dir, int domain, const std::string& as = "",
                  const std::string& security = "") {
  std::string cmd = (test::BinaryDir() + "/tests/vigil_test_intruder") + " --domain " +
                    std::to_string(domain) + " --profile " + Profile() + " --report " +
                    dir.File("intruder.json");
  if (!as.empty()) cmd += " --security " + security + " --as " + as;
  const auto r = RunShell(cmd + " > " + dir.File("intruder.log") + " 2>&1 & echo $!");
  return std::stoi(r.out);
}

nlohmann::json StopIntruder(const ScratchDir& dir, int pid) {
  kill(pid, SIGTERM);
  EXPECT_EQ(WaitExit(pid, 30), 0) << "the intruder did not stop";
  return nlohmann::json::parse(ReadTextFile(dir.File("intruder.json")));
}

nlohmann::json Manifest(const ScratchDir& dir) {
  return nlohmann::json::parse(ReadTextFile(dir.File("manifest.json")));
}

// `vigil record diff` (wall-clock stamps ignored): 0 when the two runs are the same run.
bool SameRun(const ScratchDir& a, const ScratchDir& b, std::string* out) {
  const auto d = RunVigil({"record", "diff", a.File("run.vrec"), b.File("run.vrec")});
  *out = d.out + d.err;
  return d.exit_code == 0;
}

const nlohmann::json& AttackNamed(const nlohmann::json& report, const std::string& prefix) {
  for (const auto& a : report["attacks"])
    if (a["attack"].get<std::string>().rfind(prefix, 0) == 0) return a;
  static const nlohmann::json none;
  ADD_FAILURE() << "no attack " << prefix << " in " << report.dump(2);
  return none;
}

TEST(SecureSet, RunsToThePlainRunsRecordingWhileAnOutsiderReadsAndForgesNothing) {
  ScratchDir plain("sec-plain"), secure("sec-secure"), idir("sec-intruder");
  const auto p = LaunchSecure(plain, 142, "20", {"--insecure"});
  ASSERT_EQ(p.exit_code, 0) << p.err;
  EXPECT_NE(p.out.find("security: OFF (--insecure)"), std::string::npos) << p.out;
  EXPECT_FALSE(Manifest(plain)["outcome"]["security"]["enabled"].get<bool>());

  const int intruder = StartIntruder(idir, 143);
  // With a viewer, which joins with the observer certificate (reads only, docs/view.md).
  const auto s = LaunchSecure(secure, 143, "20", {"--view", "28143"});
  const auto report = StopIntruder(idir, intruder);
  ASSERT_EQ(s.exit_code, 0) << s.err << SetLogs(secure);
  EXPECT_NE(ReadTextFile(secure.File("logs/view.log")).find("observing run"), std::string::npos)
      << ReadTextFile(secure.File("logs/view.log"));
  EXPECT_NE(s.out.find("security: DDS Security on"), std::string::npos) << s.out;
  const auto m = Manifest(secure)["outcome"]["security"];
  EXPECT_TRUE(m["enabled"].get<bool>());
  EXPECT_TRUE(m["created_for_this_run"].get<bool>());
  // The run's keys are the owner's only.
  const auto key = std::filesystem::status(secure.File("security/participants/world/key.pem"));
  EXPECT_EQ(
      key.permissions() & (std::filesystem::perms::group_all | std::filesystem::perms::others_all),
      std::filesystem::perms::none);

  // Unauthenticated: nothing of the set matched it, either way.
  for (const auto& r : report["reads"]) {
    EXPECT_EQ(r["remote_writers"].get<int>(), 0) << r.dump();
    EXPECT_EQ(r["samples"].get<std::uint64_t>(), 0u) << r.dump();
  }
  for (const auto& a : report["attacks"]) {
    EXPECT_TRUE(a["writer_created"].get<bool>()) << "a plain participant can create writers";
    EXPECT_EQ(a["remote_readers"].get<int>(), 0) << a.dump();
  }
  std::string diff;
  EXPECT_TRUE(SameRun(plain, secure, &diff)) << diff;
}

TEST(SecureSet, AHolderOfAgent1sCertificateCannotSpeakForAnyoneElse) {
  ScratchDir plain("sec-plain2"), secure("sec-holder"), idir("sec-holder-intruder");
  ScratchDir pki("sec-pki");
  const std::string sec = pki.File("set");
  const auto init = RunVigil({"security", "init", sec, "--scenario", PackedScenario(pki)});
  ASSERT_EQ(init.exit_code, 0) << init.err;
  const auto p = LaunchSecure(plain, 144, "20", {"--insecure"});
  ASSERT_EQ(p.exit_code, 0) << p.err;

  const int intruder = StartIntruder(idir, 145, "agent/1", sec);
  const auto s = LaunchSecure(secure, 145, "20", {"--secure", sec});
  const auto report = StopIntruder(idir, intruder);
  ASSERT_EQ(s.exit_code, 0) << s.err << SetLogs(secure);
  EXPECT_FALSE(Manifest(secure)["outcome"]["security"]["created_for_this_run"].get<bool>());

  // Access control: agent/1's permissions allow no AgentCommand, Clock, WorldState, and no
  // partition but its own (so neither "planner", "world", "agent/2" nor a phantom "agent/9").
  for (const auto* name :
       {"AgentCommand as the planner", "final Clock as the world", "WorldState as the world",
        "AgentState as agent/2", "AgentState of a phantom", "StepDone as the planner"})
    EXPECT_FALSE(AttackNamed(report, name)["writer_created"].get<bool>()) << name;
  // Its own partition with another's stamp: delivered, and dropped by the source check.
  const auto& stamped = AttackNamed(report, "AgentState stamped agent/2");
  EXPECT_TRUE(stamped["writer_created"].get<bool>());
  EXPECT_GT(stamped["remote_readers"].get<int>(), 0) << "the set's readers matched it";
  EXPECT_NE(ReadTextFile(secure.File("logs/world.log"))
                .find("refused a sample stamped 'agent/2' by a writer in partition 'agent/1'"),
            std::string::npos)
      << SetLogs(secure);
  std::string diff;
  EXPECT_TRUE(SameRun(plain, secure, &diff)) << "forged samples were recorded or used:\n" << diff;
}

TEST(SecureSet, BadSecurityFilesStopTheLaunchNamingTheParticipantAndTheFile) {
  ScratchDir pki("sec-bad"), out("sec-bad-out");
  const std::string sec = pki.File("set");
  ASSERT_EQ(RunVigil({"security", "init", sec, "--scenario", SourcePath(kScenario)}).exit_code, 0);
  // agent/2 holding agent/1's certificate and key.
  for (const auto* f : {"cert.pem", "key.pem"})
    std::filesystem::copy_file(sec + "/participants/agent_1/" + f,
                               sec + "/participants/agent_2/" + f,
                               std::filesystem::copy_options::overwrite_existing);
  auto r = RunVigil({"launch", SourcePath(kScenario), "--domain", "146", "--out", out.path(),
                     "--profile", Profile(), "--secure", sec});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("agent/2"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("participants/agent_2/cert.pem"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out.File("processes.json"))) << "nothing was started";

  // A tampered governance document: a process started by hand refuses to start (exit 2).
  std::string gov = ReadTextFile(sec + "/governance.p7s");
  gov.replace(gov.find("<rtps_protection_kind>ENCRYPT"), 29, "<rtps_protection_kind>NONE   ");
  WriteTextFile(sec + "/governance.p7s", gov);
  const auto w =
      RunShell(test::BinaryDir() + "/services/bin/vigil-world --domain 146" + " --scenario " +
               SourcePath(kScenario) + " --profile " + Profile() + " --security " + sec + " 2>&1");
  EXPECT_EQ(w.exit_code, 2) << w.out;
  EXPECT_NE(w.out.find("governance.p7s"), std::string::npos) << w.out;
}

}  // namespace
}  // namespace vigil::test
