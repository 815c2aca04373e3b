// DDS process sets started by `vigil launch` (each test on its own domain id, so they can run side
// by side): the full set in both variants checked on its recording, the recording equal to the
// in-process one, a clean stop on SIGINT, and start-up failures named (losses, faults and rejoins:
// resilience_test.cc).
#include <gtest/gtest.h>

#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include "services/io/recording.h"
#include "tests/dds/set_support.h"
#include "tests/support/sensing_example.h"
#include "tests/support/test_support.h"
#include "tools/common/run_summary.h"

namespace vigil {
namespace {

using namespace test;  // tests/dds/set_support.h

class ProcessSetTest : public ::testing::TestWithParam<std::pair<std::string, int>> {};

TEST_P(ProcessSetTest, FullSetVisitsEveryStationaryAgentAndRecordsWhatOneProcessWould) {
  const auto [variant, domain] = GetParam();
  test::ScratchDir dir("dds-" + variant);
  const auto r = Launch(dir, domain, variant, "30");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto rec = io::ReadRecording(dir.File("run.vrec"));
  ASSERT_TRUE(rec.has_end);
  EXPECT_EQ(rec.end.reason(), "completed");
  EXPECT_EQ(rec.header.transport(), "dds");
  EXPECT_EQ(rec.header.variant(), variant);
  const auto spec = runsum::SpecOfRecording(rec, dir.File("run.vrec"));
  const auto m = runsum::MetricsOfRecording(rec, spec);
  EXPECT_TRUE(m.AllVisited());
  EXPECT_EQ(m.missed_deadlines, 0u);
  std::set<std::string> sources;
  for (const auto& x : rec.records) sources.insert(x.source());
  EXPECT_EQ(sources.count("planner"), variant == "central" ? 1u : 0u);
  EXPECT_EQ(sources.count("sensor/6"), 1u);
  // The manifest names every process with its command line.
  const auto manifest = nlohmann::json::parse(test::ReadTextFile(dir.File("manifest.json")));
  EXPECT_EQ(manifest["processes"].size(), variant == "central" ? 11u : 10u);
  EXPECT_EQ(manifest["scenario_sha256"], rec.header.scenario_sha256());
  // What the set cost per step, read from /proc every 0.25 s of the run (301 steps take longer).
  const auto& cost = manifest["outcome"]["lockstep_cost"];
  ASSERT_TRUE(cost.is_object()) << manifest.dump();
  EXPECT_GT(cost["steps"].get<double>(), 0.0) << cost.dump();
  EXPECT_GT(cost["cpu_ms_per_step"].get<double>(), 0.0) << cost.dump();
  EXPECT_GT(cost["voluntary_switches_per_step"].get<double>(), 1.0) << cost.dump();
  EXPECT_GE(cost["context_switches_per_step"].get<double>(),
            cost["voluntary_switches_per_step"].get<double>())
      << cost.dump();
  // Determinism: the same scenario and seed in one process give the same samples.
  EXPECT_TRUE(EqualsInProcessRun(dir.File("run.vrec"), kScenario,
                                 {"--variant", variant, "--mission-time", "30"}));
}

INSTANTIATE_TEST_SUITE_P(Variants, ProcessSetTest,
                         ::testing::Values(std::make_pair(std::string("central"), 121),
                                           std::make_pair(std::string("decentralized"), 122)));

// Above 32 participants on one host a plain set runs its own Discovery Server: a 33-process set
// (28 stationary agents, one per process, and the shipped team's two UAVs) starts, and records
// what one process records.
std::string BigSetScenario(const test::ScratchDir& dir) {
  auto sc = nlohmann::json::parse(test::ReadTextFile(test::SourcePath(kScenario)));
  sc["stationary"] = nlohmann::json::array();
  for (int i = 0; i < 28; ++i)
    sc["stationary"].push_back({{"id", i + 1},
                                {"name", "s" + std::to_string(i + 1)},
                                {"position", {{"x", 10 + 16 * (i % 6)}, {"y", 10 + 16 * (i / 6)}}},
                                {"deadline", 400}});
  sc["runtime"]["sensors_per_process"] = 1;  // the launcher would pack them otherwise
  const std::string scenario = dir.File("big.json");
  test::WriteTextFile(scenario, sc.dump(1));
  return scenario;
}

TEST(BigSet, AboveThirtyTwoParticipantsItRunsItsOwnDiscoveryServerAndRecordsTheInProcessRun) {
  test::ScratchDir dir("dds-big");
  const std::string scenario = BigSetScenario(dir);
  const auto r = Launch(dir, 161, "central", "5", scenario);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err << SetLogs(dir);
  EXPECT_NE(r.err.find("the set's own"), std::string::npos) << r.err;
  EXPECT_NE(test::ReadTextFile(dir.File("logs/discovery_server.log")).find("SERVER"),
            std::string::npos);
  const auto manifest = nlohmann::json::parse(test::ReadTextFile(dir.File("manifest.json")));
  EXPECT_EQ(manifest["processes"].size(), 33u);
  EXPECT_TRUE(EqualsInProcessRun(dir.File("run.vrec"), scenario,
                                 {"--variant", "central", "--mission-time", "5"}));
}

// The same set with simple discovery (--peers, what a secure set uses): its processes leave
// without announcing it (Fast DDS 2.9.1 aborted processes of a 51-process set on PDP.cpp:1140
// when all left at once), and the launcher removes what they leave in /dev/shm.
std::set<std::string> ShmEntries() {
  std::set<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator("/dev/shm"))
    names.insert(e.path().filename().string());
  return names;
}

TEST(BigSet, WithSimpleDiscoveryItsProcessesLeaveSilentlyAndNothingIsLeftInSharedMemory) {
  test::ScratchDir dir("dds-big-peers");
  const std::string scenario = BigSetScenario(dir);
  const auto before = ShmEntries();
  const auto r = Launch(dir, 184, "central", "5", scenario, {"--peers", "127.0.0.1"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err << SetLogs(dir);
  EXPECT_EQ(r.err.find("signal"), std::string::npos) << r.err;
  const auto manifest = nlohmann::json::parse(test::ReadTextFile(dir.File("manifest.json")));
  ASSERT_EQ(manifest["processes"].size(), 33u);
  for (const auto& p : manifest["processes"])
    EXPECT_NE(p["command"].get<std::string>().find("--leave-silently 1"), std::string::npos)
        << p["command"];
  for (const auto& n : ShmEntries()) EXPECT_TRUE(before.count(n)) << "left in /dev/shm: " << n;
  EXPECT_TRUE(EqualsInProcessRun(dir.File("run.vrec"), scenario,
                                 {"--variant", "central", "--mission-time", "5"}));
}

// The pursuit mission (intruder in the world, detections in the sensors, Algorithm 3.7 in the
// planner) flown by the same process set, with the same samples as in one process.
TEST(PursuitOverDds, TheProcessSetFliesThePursuitMissionAsOneProcessWould) {
  const std::string scenario = "sim/scenarios/pursuit-A2.json";
  test::ScratchDir dir("dds-pursuit");
  const auto r = Launch(dir, 128, "central", "10", scenario);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("intruders:"), std::string::npos) << r.out;
  const auto rec = io::ReadRecording(dir.File("run.vrec"));
  ASSERT_TRUE(rec.has_end);
  EXPECT_EQ(rec.end.reason(), "completed");
  EXPECT_EQ(rec.header.mission(), "pursuit");
  const auto spec = runsum::SpecOfRecording(rec, dir.File("run.vrec"));
  const auto m = runsum::MetricsOfRecording(rec, spec);
  EXPECT_GT(m.intruders, 0u);
  // sensor/9 is a process of the set, and every step counts a StepDone of every member (the
  // recording holds no StepDones since protocol 7: the next Clock counts them).
  const auto manifest = nlohmann::json::parse(test::ReadTextFile(dir.File("manifest.json")));
  std::set<std::string> names;
  for (const auto& p : manifest["processes"]) names.insert(p["name"].get<std::string>());
  EXPECT_EQ(names.count("sensor/9"), 1u);
  for (const auto& x : rec.records) {
    if (!x.has_clock() || x.clock().step() == 0) continue;
    EXPECT_EQ(x.clock().expected(static_cast<int>(sim::Topic::kStepDone)), names.size() - 1)
        << "StepDones of step " << x.clock().step() - 1;
    EXPECT_TRUE(x.clock().dropped().empty()) << x.clock().step();
  }
  EXPECT_TRUE(EqualsInProcessRun(dir.File("run.vrec"), scenario, {"--mission-time", "10"}));
}

// Decentralized pursuit: no planner; every agent runs a replica of the authority on the answers
// and capture events it reads itself and keeps its own command. Same samples as in one process.
TEST(PursuitOverDds, TheDecentralizedSetFliesItAsOneProcessWould) {
  const std::string scenario = "sim/scenarios/pursuit-B2.json";
  test::ScratchDir dir("dds-pursuit-dec");
  const auto r = Launch(dir, 164, "decentralized", "10", scenario);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err << SetLogs(dir);
  const auto manifest = nlohmann::json::parse(test::ReadTextFile(dir.File("manifest.json")));
  for (const auto& p : manifest["processes"]) EXPECT_NE(p["name"], "planner");
  const auto rec = io::ReadRecording(dir.File("run.vrec"));
  ASSERT_TRUE(rec.has_end);
  EXPECT_EQ(rec.end.reason(), "completed");
  const auto spec = runsum::SpecOfRecording(rec, dir.File("run.vrec"));
  EXPECT_GT(runsum::MetricsOfRecording(rec, spec).intruders, 0u);
  EXPECT_TRUE(EqualsInProcessRun(dir.File("run.vrec"), scenario,
                                 {"--variant", "decentralized", "--mission-time", "10"}));
}

// The tours mission: the planner sends the `vigil tours` schedule of fuel-two-prices as routes,
// the agent buys fuel at the depots up to the schedule's levels, the world prices each purchase.
// The recording of the process set is the in-process run's, purchases included.
TEST(ToursOverDds, TheScheduleFlownBySeparateProcessesIsTheInProcessRun) {
  const std::string scenario = "sim/scenarios/fuel-two-prices.json";
  test::ScratchDir dir("dds-tours");
  const auto r = Launch(dir, 175, "central", "45", scenario);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err << SetLogs(dir);
  const auto rec = io::ReadRecording(dir.File("run.vrec"));
  ASSERT_TRUE(rec.has_end);
  EXPECT_EQ(rec.end.reason(), "completed");
  const auto spec = runsum::SpecOfRecording(rec, dir.File("run.vrec"));
  const auto m = runsum::MetricsOfRecording(rec, spec);
  EXPECT_GE(m.purchases.size(), 3u) << "E, K and E again within 45 time units";
  EXPECT_EQ(m.missed_deadlines, 0u);
  EXPECT_NE(r.out.find("schedule's rate:  1.3333"), std::string::npos) << r.out;
  EXPECT_TRUE(EqualsInProcessRun(dir.File("run.vrec"), scenario, {"--mission-time", "45"}));
}

// tours-team decentralized: each agent runs the online plan's coordinator on what its teammate
// announced and buys at the depots; no planner process.
TEST(ToursOverDds, TheDecentralizedTeamBuysFuelAsOneProcessWould) {
  const std::string scenario = "sim/scenarios/tours-team.json";
  test::ScratchDir dir("dds-tours-team");
  const auto r = Launch(dir, 178, "decentralized", "60", scenario);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err << SetLogs(dir);
  const auto rec = io::ReadRecording(dir.File("run.vrec"));
  const auto spec = runsum::SpecOfRecording(rec, dir.File("run.vrec"));
  EXPECT_GE(runsum::MetricsOfRecording(rec, spec).purchases.size(), 2u);
  EXPECT_TRUE(EqualsInProcessRun(dir.File("run.vrec"), scenario,
                                 {"--variant", "decentralized", "--mission-time", "60"}));
}

// Placement feeds pursuit: `vigil place --template pursuit-A2.json` writes a mission whose road
// network has junctions (graph nodes without a sensor); its process set (no sensor process for a
// junction) records what one process does.
TEST(PursuitOverDds, APlacedMissionWithJunctionsFliesAsOneProcessWould) {
  test::ScratchDir dir("dds-placed-pursuit");
  const auto placed =
      test::RunVigil({"place", test::SourcePath("sim/scenarios/placement-fig4-3.json"),
                      "--objective", "penalty", "--write-scenario", dir.File("s.json"),
                      "--template", test::SourcePath("sim/scenarios/pursuit-A2.json")});
  ASSERT_EQ(placed.exit_code, 0) << placed.err;
  test::ScratchDir run("dds-placed-pursuit-run");
  const auto r = Launch(run, 180, "central", "20", dir.File("s.json"));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err << SetLogs(run);
  const auto manifest = nlohmann::json::parse(test::ReadTextFile(run.File("manifest.json")));
  for (const auto& p : manifest["processes"])
    EXPECT_EQ(std::string(p["name"]).find("sensor/1"), std::string::npos) << "node 1 is a junction";
  EXPECT_TRUE(
      EqualsInProcessRun(run.File("run.vrec"), dir.File("s.json"), {"--mission-time", "20"}));
}

// The sensing mission: the world walks the object, each sensor process draws its readings, the
// agents collect them and the planner fuses them; the recording is the one process's.
TEST(SensingOverDds, TheSetMeasuresAndCollectsAsOneProcessWould) {
  test::ScratchDir dir("dds-sensing");
  const auto placed = test::PlaceSensingExample(dir, 0);
  ASSERT_FALSE(placed.scenario.empty()) << placed.walk;
  test::ScratchDir run("dds-sensing-run");
  const auto r = Launch(run, 181, "central", "1000", placed.scenario);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err << SetLogs(run);
  EXPECT_NE(r.out.find("sensing (fused"), std::string::npos) << r.out;
  const auto rec = io::ReadRecording(run.File("run.vrec"));
  const auto spec = runsum::SpecOfRecording(rec, run.File("run.vrec"));
  std::uint64_t scored = 0;
  for (const auto& site : runsum::MetricsOfRecording(rec, spec).sensing)
    scored += site.absent + site.present;
  EXPECT_GT(scored, 150u) << "readings collected and scored";
  EXPECT_TRUE(
      EqualsInProcessRun(run.File("run.vrec"), placed.scenario, {"--mission-time", "1000"}));
}

// The marsupial pair: the carrier and the passenger processes fly their solved paths, the world
// integrates I and J; the recording (the "information reached" event with J included) is the one
// process's.
TEST(MarsupialOverDds, ThePairFliesAsOneProcessWould) {
  const std::string scenario = "sim/scenarios/marsupial-pair.json";
  test::ScratchDir dir("dds-marsupial");
  const auto r = Launch(dir, 182, "central", "5", scenario);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err << SetLogs(dir);
  EXPECT_NE(r.out.find("I_f reached at t_f = 4.666"), std::string::npos) << r.out;
  EXPECT_TRUE(EqualsInProcessRun(dir.File("run.vrec"), scenario, {"--mission-time", "5"}));
}

// The mixed team in one set: placed sensors measuring the intruder, two UAVs buying fuel at
// priced depots, a marsupial pair flying its paths. The recording is the one process's.
TEST(MixedTeamOverDds, EveryAgentKindInOneSetRecordsWhatOneProcessWould) {
  const std::string scenario = "sim/scenarios/mixed-team.json";
  test::ScratchDir dir("dds-mixed");
  const auto r = Launch(dir, 183, "central", "60", scenario);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err << SetLogs(dir);
  EXPECT_NE(r.out.find("I_f reached"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("sensing (fused"), std::string::npos) << r.out;
  EXPECT_TRUE(EqualsInProcessRun(dir.File("run.vrec"), scenario, {"--mission-time", "60"}));
}

TEST(ProcessSetStop, SigintStopsEveryProcessAndClosesTheRecording) {
  test::ScratchDir dir("dds-sigint");
  const auto shm_before = ShmEntries();
  const int launcher = StartRunning(dir, 123);
  ASSERT_NE(launcher, -1) << SetLogs(dir);
  const auto children = ChildPids(dir);
  ASSERT_EQ(kill(LauncherPid(dir), SIGINT), 0);
  ASSERT_EQ(WaitExit(launcher), 0) << "vigil launch did not stop";
  EXPECT_EQ(LaunchExitCode(dir), 130);
  for (int pid : children) EXPECT_FALSE(Alive(pid)) << "process " << pid << " left behind";
  const auto rec = io::ReadRecording(dir.File("run.vrec"));
  EXPECT_TRUE(rec.has_end);
  EXPECT_FALSE(rec.torn);
  EXPECT_EQ(rec.end.reason(), "interrupted");
  // Every step up to the last is complete: the last record's step has its world Clock before it.
  EXPECT_GT(rec.records.size(), 500u);
  const auto out = test::ReadTextFile(dir.File("launch.out"));
  EXPECT_NE(out.find("interrupted"), std::string::npos) << out;
  // Our processes left no shared-memory segments (checked when no other set started meanwhile).
  std::set<std::string> added;
  for (const auto& e : ShmEntries())
    if (!shm_before.count(e)) added.insert(e);
  if (test::RunShell("pgrep -x vigil-world").exit_code != 0) {
    EXPECT_TRUE(added.empty()) << "left in /dev/shm: " << *added.begin();
  }
}

TEST(ProcessSetStart, AMissingProfileIsRefusedBeforeAnyProcessStarts) {
  // A bad --profile is bad input (exit 2, the file named), found before the set is started.
  test::ScratchDir dir("dds-noprofile");
  const auto r =
      test::RunVigil({"launch", test::SourcePath(kScenario), "--domain", "125", "--mission-time",
                      "5", "--out", dir.path(), "--profile", dir.File("missing.xml")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("missing.xml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("cannot read"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("logs"))) << "no process was started";
}

TEST(ProcessSetStart, ABadScenarioIsRefusedNamingTheField) {
  test::ScratchDir dir("dds-badsc");
  auto text = test::ReadTextFile(test::SourcePath(kScenario));
  text.replace(text.find("\"deadline\": 40"), 14, "\"deadline\": -4");
  test::WriteTextFile(dir.File("s.json"), text);
  const auto r =
      test::RunVigil({"launch", dir.File("s.json"), "--domain", "126", "--out", dir.path()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("stationary[0].deadline"), std::string::npos) << r.err;
  // The world executable refuses it on its own too, with the same field.
  const auto w =
      test::RunShell(test::BinaryDir() + "/services/bin/vigil-world --domain 126 --profile " +
                     Profile() + " --scenario " + dir.File("s.json"));
  EXPECT_EQ(w.exit_code, 2);
  EXPECT_NE(w.err.find("stationary[0].deadline"), std::string::npos) << w.err;
}

}  // namespace
}  // namespace vigil
