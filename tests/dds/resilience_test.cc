// A process set that survives its participants, with real processes: a SIGKILLed agent, sensor or
// planner is dropped and the mission goes on (the planner's loss fails over to decentralized
// decisions), a respawned logger leaves no gap in the recording, a second world or a second
// launch on a busy domain does no harm, the exit code tells the truth, /dev/shm is left clean,
// and a run with scheduled faults records exactly what the in-process run of the same schedule
// records (sim/lockstep.h, docs/runtime.md "Membership, loss and faults").
#include <gtest/gtest.h>

#include <signal.h>

#include <regex>

#include "tests/dds/set_support.h"
#include "tools/common/run_summary.h"

namespace vigil {
namespace {

using namespace test;  // tests/dds/set_support.h

// Events of one kind in a recording, as "text@step".
std::vector<std::string> Events(const io::Recording& rec, sim::EventKind kind) {
  std::vector<std::string> v;
  for (const auto& r : rec.records)
    if (r.has_mission_event() && r.mission_event().kind() == static_cast<std::uint32_t>(kind))
      v.push_back(r.mission_event().text() + "@" + std::to_string(r.step()));
  return v;
}

// No step is missing: every step from 0 to the last has its Clock.
bool EveryStepHasItsClock(const io::Recording& rec) {
  std::uint64_t next = 0;
  for (const auto& r : rec.records)
    if (r.has_clock()) {
      if (r.clock().step() != next) return false;
      ++next;
    }
  return next > 0;
}

// Entries this test's set added to /dev/shm (checked only when no other set runs meanwhile).
void ExpectNoShmLeft(const std::set<std::string>& before) {
  if (RunShell("pgrep -x vigil-world").exit_code == 0) return;
  std::vector<std::string> added;
  for (const auto& e : ShmEntries()) {
    if (before.count(e)) continue;
    // One a live process still maps is not the set's to remove (the launcher says so); what
    // nobody holds must be gone.
    if (MappedByAnyProcess(e)) {
      std::cerr << "/dev/shm/" << e << " is still mapped by a live process\n";
      continue;
    }
    added.push_back(e);
  }
  EXPECT_TRUE(added.empty()) << added.size() << " entries left in /dev/shm, e.g. " << added[0];
}

// Kills `who` of a running 60-time-unit set once it runs, then lets the set finish.
struct KillResult {
  int launch_exit = -1;
  io::Recording rec;
  std::string out, err, world_log;
};
KillResult KillAndFinish(const ScratchDir& dir, int domain, const std::string& who,
                         const std::string& extra = "") {
  KillResult k;
  const int launcher = StartRunning(dir, domain, "60", extra);
  if (launcher == -1) {
    ADD_FAILURE() << SetLogs(dir);
    return k;
  }
  const auto pids = ChildPids(dir, who);
  EXPECT_EQ(pids.size(), 1u) << who;
  if (!pids.empty()) {
    EXPECT_EQ(kill(pids[0], SIGKILL), 0);
  }
  EXPECT_EQ(WaitExit(launcher, 120), 0) << "the set did not finish after " << who << " died";
  k.out = ReadTextFile(dir.File("launch.out"));
  k.err = ReadTextFile(dir.File("launch.err"));
  k.world_log = ReadTextFile(dir.File("logs/world.log"));
  k.launch_exit = LaunchExitCode(dir);
  k.rec = io::ReadRecording(dir.File("run.vrec"));
  return k;
}

class LossTest : public ::testing::TestWithParam<std::tuple<std::string, std::string, int>> {};

TEST_P(LossTest, AKilledParticipantIsDroppedAndTheMissionGoesOn) {
  const auto [who, variant, domain] = GetParam();
  ScratchDir dir("loss");
  const auto shm_before = ShmEntries();
  const auto k = KillAndFinish(dir, domain, who, " --variant " + variant);
  ASSERT_TRUE(k.rec.has_end) << k.err << SetLogs(dir);
  EXPECT_EQ(k.rec.end.reason(), "completed") << k.err;
  EXPECT_EQ(k.launch_exit, 0) << "a tolerated loss is not a failure";
  EXPECT_FALSE(k.rec.torn);
  EXPECT_TRUE(EveryStepHasItsClock(k.rec));
  // The loss is recorded (who, at which step) and the launcher lists it.
  const auto lost = Events(k.rec, sim::EventKind::kParticipantLost);
  std::string lost_text;
  for (const auto& l : lost) lost_text += l + " ";
  ASSERT_EQ(lost.size(), 1u) << lost_text << "\n" << k.err << k.world_log;
  EXPECT_EQ(lost[0].substr(0, lost[0].find('@')), who);
  EXPECT_NE(k.out.find("processes lost and tolerated: 1"), std::string::npos) << k.out;
  EXPECT_NE(k.world_log.find("lost " + who), std::string::npos) << k.world_log;
  EXPECT_NE(k.world_log.find("killed by signal 9"), std::string::npos)
      << "the launcher's report, not a timeout, detected the death:\n"
      << k.world_log;
  if (who == "planner") {
    const auto changed = Events(k.rec, sim::EventKind::kVariantChanged);
    ASSERT_EQ(changed.size(), 1u);
    EXPECT_NE(changed[0].find("decentralized"), std::string::npos) << changed[0];
  }
  // The rest of the team keeps monitoring: commands or decisions go on after the loss.
  const std::uint64_t lost_step = std::stoull(lost[0].substr(lost[0].find('@') + 1));
  std::size_t states_after = 0;
  for (const auto& r : k.rec.records)
    if (r.step() > lost_step && r.has_agent_state() && r.source() == "agent/1") ++states_after;
  EXPECT_GT(states_after, 100u);
  ExpectNoShmLeft(shm_before);
}

INSTANTIATE_TEST_SUITE_P(
    Participants, LossTest,
    ::testing::Values(std::make_tuple(std::string("agent/2"), std::string("central"), 131),
                      std::make_tuple(std::string("agent/2"), std::string("decentralized"), 132),
                      std::make_tuple(std::string("sensor/3"), std::string("central"), 133),
                      std::make_tuple(std::string("planner"), std::string("central"), 134)),
    [](const auto& param_info) {  // not `info`: the macro's own parameter has that name
      std::string n = std::get<0>(param_info.param) + "_" + std::get<1>(param_info.param);
      for (auto& c : n)
        if (c == '/') c = '_';
      return n;
    });

TEST(Respawn, ARespawnedLoggerLeavesNoGapInTheRecording) {
  ScratchDir dir("respawn-logger");
  const auto k = KillAndFinish(dir, 135, "logger", " --respawn 1");
  ASSERT_TRUE(k.rec.has_end) << k.err << SetLogs(dir);
  EXPECT_EQ(k.rec.end.reason(), "completed");
  EXPECT_TRUE(EveryStepHasItsClock(k.rec)) << "a gap in the recording";
  EXPECT_NE(k.err.find("respawned logger"), std::string::npos) << k.err;
  // The same samples as one process records (a logger's loss is invisible in the recording).
  EXPECT_TRUE(EqualsInProcessRun(dir.File("run.vrec"), kScenario, {"--mission-time", "60"}));
}

// The same fault schedule flown by real processes (SIGKILL, a fresh process, SIGSTOP/SIGCONT) and
// in one process gives the same recording.
class FaultTwinTest : public ::testing::TestWithParam<std::tuple<std::string, std::string, int>> {};

TEST_P(FaultTwinTest, AFaultedDdsRunRecordsWhatItsInProcessTwinRecords) {
  const auto [variant, faults, domain] = GetParam();
  ScratchDir dir("twin-dds");
  const auto r = Launch(dir, domain, variant, "60", kScenario, {"--fault", faults});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err << SetLogs(dir);
  EXPECT_TRUE(
      EqualsInProcessRun(dir.File("run.vrec"), kScenario,
                         {"--variant", variant, "--mission-time", "60", "--fault", faults}));
  const auto rec = io::ReadRecording(dir.File("run.vrec"));
  EXPECT_FALSE(Events(rec, sim::EventKind::kParticipantLost).empty());
  EXPECT_FALSE(Events(rec, sim::EventKind::kParticipantJoined).empty());
  // Each restarted process was admitted once it and the members it exchanges samples with had
  // matched each other (the join handshake), not after a fixed wait.
  const std::string world_log = ReadTextFile(dir.File("logs/world.log"));
  for (const std::string who : {"sensor/4", "agent/2", "sensor/2", "agent/1"}) {
    if (faults.find(who + ":restart") == std::string::npos) continue;
    EXPECT_NE(world_log.find(who + " admitted after the join handshake"), std::string::npos)
        << world_log;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Schedules, FaultTwinTest,
    ::testing::Values(
        std::make_tuple(std::string("central"),
                        std::string("100:agent/2:crash,130:sensor/4:crash,180:sensor/4:restart,"
                                    "220:agent/2:restart,250:planner:crash,300:sensor/3:pause:1.5"),
                        136),
        std::make_tuple(std::string("decentralized"),
                        std::string("120:sensor/2:crash,150:agent/1:crash,200:sensor/2:restart,"
                                    "260:agent/1:restart,320:agent/2:pause:1.5"),
                        137)));

TEST(SecondSet, ASecondWorldOnTheDomainIsRefusedAndTheRunningSetNeverNotices) {
  ScratchDir dir("second-world");
  // The running set is held while the newcomers try: sensor/1 is stopped (SIGSTOP) until they are
  // done, which a pause shorter than the step timeout survives without a trace in the recording.
  // The step timeout is 30 s here, so that a slow machine still finishes the checks within it
  // (601 steps once took 2 s: without the hold the set could end before the newcomers look).
  auto scenario = nlohmann::json::parse(ReadTextFile(SourcePath(kScenario)));
  scenario["runtime"]["step_timeout"] = 30;
  const std::string held = dir.File("held.json");
  WriteTextFile(held, scenario.dump(2));
  const int launcher = StartRunning(dir, 138, "60", "", held);
  ASSERT_NE(launcher, -1) << SetLogs(dir);
  const int sensor = ChildPids(dir, "sensor/1").at(0);
  ASSERT_EQ(kill(sensor, SIGSTOP), 0);
  const auto w =
      RunShell(test::BinaryDir() +
               "/services/bin/vigil-world --domain 138 --discovery-timeout 20 --profile " +
               Profile() + " --scenario " + SourcePath(kScenario));
  // A second launch by mistake is refused the same way.
  ScratchDir dir2("second-launch");
  const auto l2 = RunVigil({"launch", SourcePath(kScenario), "--domain", "138", "--mission-time",
                            "5", "--discovery-timeout", "20", "--out", dir2.path(), "--profile",
                            Profile(), "--insecure"});
  ASSERT_EQ(kill(sensor, SIGCONT), 0);
  EXPECT_EQ(w.exit_code, 1) << w.err;
  EXPECT_NE(w.err.find("domain 138 is in use"), std::string::npos) << w.err;
  EXPECT_EQ(l2.exit_code, 1);
  EXPECT_NE(l2.err.find("domain 138 is in use"), std::string::npos) << l2.err;
  ASSERT_EQ(WaitExit(launcher, 120), 0);
  EXPECT_EQ(LaunchExitCode(dir), 0);
  const auto out = ReadTextFile(dir.File("launch.out"));
  EXPECT_EQ(out.find("processes lost"), std::string::npos) << out;
  EXPECT_TRUE(EqualsInProcessRun(dir.File("run.vrec"), held, {"--mission-time", "60"}));
}

TEST(ExitCode, AKilledWorldEndsTheSetWithExitOneNamingTheWorld) {
  ScratchDir dir("world-killed");
  const auto shm_before = ShmEntries();
  const int launcher = StartRunning(dir, 139, "100000");
  ASSERT_NE(launcher, -1) << SetLogs(dir);
  const auto children = ChildPids(dir);
  ASSERT_EQ(kill(ChildPids(dir, "world").at(0), SIGKILL), 0);
  ASSERT_EQ(WaitExit(launcher, 120), 0) << "the set did not stop after the world died";
  EXPECT_EQ(LaunchExitCode(dir), 1);
  const auto err = ReadTextFile(dir.File("launch.err"));
  EXPECT_NE(err.find("process world failed"), std::string::npos) << err;
  for (int pid : children) EXPECT_FALSE(Alive(pid)) << "process " << pid << " left behind";
  const auto manifest = nlohmann::json::parse(ReadTextFile(dir.File("manifest.json")));
  EXPECT_EQ(manifest["outcome"]["failed_process"], "world") << manifest.dump();
  ExpectNoShmLeft(shm_before);
}

}  // namespace
}  // namespace vigil
