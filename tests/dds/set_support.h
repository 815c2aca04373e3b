#pragma once
/// \file
/// Helpers of the DDS process-set tests: launching a set (in the foreground or the background),
/// waiting for it to run, its processes, what it left in /dev/shm.

#include <signal.h>

#include <cctype>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "services/io/recording.h"
#include "tests/support/test_support.h"

namespace vigil::test {

inline const std::string kScenario = "sim/scenarios/visitation-team.json";

inline std::string Profile() { return test::SourcePath("deploy/profiles/vigil.xml"); }

/// The shipped scenario with three stationary agents per vigil-sensor process (a set of 7
/// processes): a secure set does one handshake per pair of participants, so fewer participants
/// start more reliably on a loaded machine (docs/security.md). Written into `dir`; returns its
/// path.
inline std::string PackedScenario(const test::ScratchDir& dir) {
  auto text = test::ReadTextFile(test::SourcePath(kScenario));
  text.replace(text.find("\"runtime\": {"), 12, "\"runtime\": {\n    \"sensors_per_process\": 3,");
  const std::string path = dir.File("team-packed.json");
  test::WriteTextFile(path, text);
  return path;
}

// A set whose start-up never reaches step 0 is started once more, and the retry is printed. The
// two start-up races that used to cause this (a lock-order deadlock and a lost ready announcement,
// docs/runtime.md) are fixed; the retry stays as a guard for a loaded CI machine.
// A secure start-up can also end with a pair that Fast DDS 2.9.1 never authenticated: the world
// then names who never joined.
inline bool StartupFailed(const std::string& launch_err) {
  return launch_err.find("before step 0") != std::string::npos ||
         launch_err.find("not every participant joined") != std::string::npos;
}

inline test::CommandResult Launch(const test::ScratchDir& dir, int domain,
                                  const std::string& variant, const std::string& mission_time,
                                  const std::string& scenario = kScenario,
                                  const std::vector<std::string>& extra = {}) {
  const std::vector<std::string> args{"launch",
                                      test::SourcePath(scenario),
                                      "--variant",
                                      variant,
                                      "--domain",
                                      std::to_string(domain),
                                      "--mission-time",
                                      mission_time,
                                      "--discovery-timeout",
                                      "90",
                                      "--out",
                                      dir.path(),
                                      "--profile",
                                      Profile(),
                                      "--insecure"};
  auto all = args;
  all.insert(all.end(), extra.begin(), extra.end());
  auto r = test::RunVigil(all);
  if (r.exit_code != 0 && StartupFailed(r.err)) {
    std::cerr << "start-up of the set on domain " << domain << " failed; retrying once:\n"
              << r.err << "\n";
    r = test::RunVigil(all);
  }
  return r;
}

// Starts `vigil launch` in the background; returns its pid.
/// `extra`: more options (e.g. " --fault ..."); `mission_time` "100000" runs until stopped.
inline int LaunchInBackground(const test::ScratchDir& dir, int domain,
                              const std::string& mission_time = "100000",
                              const std::string& extra = "",
                              const std::string& scenario = kScenario) {
  const auto r = test::RunShell(
      "(" + test::VigilCli() + " launch " + test::SourcePath(scenario) + " --domain " +
      std::to_string(domain) + " --mission-time " + mission_time +
      " --discovery-timeout 90 --out " + dir.path() + " --profile " + Profile() + " --insecure" +
      extra + " > " + dir.File("launch.out") + " 2> " + dir.File("launch.err") + "; echo $? > " +
      dir.File("launch.exit") + ") > /dev/null 2>&1 & echo $!");
  return std::stoi(r.out);
}

/// The exit code of a launch started by LaunchInBackground, once it ended (-1 before).
inline int LaunchExitCode(const test::ScratchDir& dir) {
  const auto text = test::ReadTextFile(dir.File("launch.exit"));
  return text.empty() ? -1 : std::stoi(text);
}

/// The pid of `vigil launch` itself (LaunchInBackground returns its shell's).
inline int LauncherPid(const test::ScratchDir& dir) {
  const auto j = nlohmann::json::parse(test::ReadTextFile(dir.File("processes.json")));
  return j["launcher_pid"].get<int>();
}

// Waits until the recording holds more than `records` records (the set is running). The bound
// exceeds launch's --discovery-timeout (90 s), so a slow discovery fails in launch, not here.
inline bool WaitForRecords(const test::ScratchDir& dir, std::size_t records) {
  for (int i = 0; i < 1200; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    try {
      if (std::filesystem::exists(dir.File("run.vrec")) &&
          io::ReadRecording(dir.File("run.vrec")).records.size() > records)
        return true;
    } catch (const std::exception&) {
    }
  }
  return false;
}

inline bool Alive(int pid) { return kill(pid, 0) == 0; }

// What launch and every process said, for the failure message of a set that did not run.
inline std::string SetLogs(const test::ScratchDir& dir) {
  return test::ReadTextFile(dir.File("launch.err")) +
         test::RunShell("tail -n 5 " + dir.path() + "/logs/* 2>&1").out;
}

/// Whether the recording `vrec` equals (`vigil record diff`, wall-clock stamps aside) what one
/// process records for `scenario` with `run_args` (e.g. --mission-time 60, --variant, --fault).
inline ::testing::AssertionResult EqualsInProcessRun(const std::string& vrec,
                                                     const std::string& scenario,
                                                     const std::vector<std::string>& run_args) {
  test::ScratchDir one("inproc");
  std::vector<std::string> args{
      "run", test::SourcePath(scenario), "--in-process", "--quiet", "--out", one.path()};
  args.insert(args.end(), run_args.begin(), run_args.end());
  const auto run = test::RunVigil(args);
  if (run.exit_code != 0) return ::testing::AssertionFailure() << "vigil run failed: " << run.err;
  const auto d = test::RunVigil({"record", "diff", one.File("run.vrec"), vrec});
  if (d.exit_code != 0) return ::testing::AssertionFailure() << d.out << d.err;
  return ::testing::AssertionSuccess();
}

/// Waits up to `seconds` for `pid` to exit; 0 when it did, -1 when it still runs.
inline int WaitExit(int pid, int seconds = 60) {
  for (int i = 0; i < seconds * 10 && Alive(pid); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  return Alive(pid) ? -1 : 0;
}

// Launches a long set in the background and waits until it runs (one retry on a failed
// start-up, as Launch does); returns the launcher's pid, or -1 when the set never ran.
inline int StartRunning(const test::ScratchDir& dir, int domain,
                        const std::string& mission_time = "100000", const std::string& extra = "",
                        const std::string& scenario = kScenario) {
  int launcher = LaunchInBackground(dir, domain, mission_time, extra, scenario);
  if (WaitForRecords(dir, 500)) return launcher;
  if (!StartupFailed(test::ReadTextFile(dir.File("launch.err")))) return -1;
  WaitExit(launcher);
  launcher = LaunchInBackground(dir, domain, mission_time, extra, scenario);
  return WaitForRecords(dir, 500) ? launcher : -1;
}

inline std::vector<int> ChildPids(const test::ScratchDir& dir, const std::string& only = "") {
  std::vector<int> pids;
  const auto j = nlohmann::json::parse(test::ReadTextFile(dir.File("processes.json")));
  for (const auto& p : j["processes"])
    if (only.empty() || p["name"] == only) pids.push_back(p["pid"].get<int>());
  return pids;
}

/// Whether some live process maps /dev/shm/NAME (read from /proc/PID/maps).
inline bool MappedByAnyProcess(const std::string& name) {
  const std::string needle = "/dev/shm/" + name;
  for (const auto& p : std::filesystem::directory_iterator("/proc")) {
    const auto pid = p.path().filename().string();
    if (pid.empty() || !std::isdigit(static_cast<unsigned char>(pid[0]))) continue;
    if (test::ReadTextFile(p.path().string() + "/maps").find(needle) != std::string::npos)
      return true;
  }
  return false;
}

inline std::set<std::string> ShmEntries() {
  std::set<std::string> s;
  for (const auto& e : std::filesystem::directory_iterator("/dev/shm"))
    if (e.path().filename().string().find("fastrtps") != std::string::npos)
      s.insert(e.path().filename().string());
  return s;
}

}  // namespace vigil::test
