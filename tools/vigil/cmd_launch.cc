// `vigil launch SCENARIO`: starts the whole DDS process set of a run (world, sensors, agents,
// planner, logger) on its own domain, waits for it to finish, stops every process cleanly and
// prints the summary. DIR/run.vrec, DIR/manifest.json, DIR/processes.json, DIR/logs/NAME.log.
#include <fcntl.h>
#include <signal.h>
#include <sys/statvfs.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <thread>

#include "services/convert/runtime_convert.h"
#include "services/io/input_error.h"
#include "services/io/json_message.h"
#include "sim/process_plan.h"
#include "tools/common/cli.h"
#include "tools/common/output.h"
#include "tools/common/run_summary.h"
#include "tools/vigil/command.h"

namespace vigil::cmd {
namespace {

std::atomic<bool> g_interrupt{false};
void OnSignal(int) { g_interrupt.store(true); }

std::string ExeDir() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? "." : p.parent_path().string();
}

struct Child {
  std::string name;
  std::vector<std::string> argv;
  pid_t pid = -1;
  bool running = false;
  int status = 0;  // waitpid status once exited
  std::string log;
};

std::string CommandLine(const std::vector<std::string>& argv) {
  std::string s;
  for (const auto& a : argv) s += (s.empty() ? "" : " ") + a;
  return s;
}

std::string LastLine(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  if (!last.empty()) return last;
  // A process that could not even write its log: say so, and whether the disk is full.
  struct statvfs fs {};
  const std::string dir = std::filesystem::path(path).parent_path().string();
  const bool full = ::statvfs(dir.c_str(), &fs) == 0 && fs.f_bavail == 0;
  return full ? "(its log is empty: the file system holding " + dir + " is full)"
              : "(its log is empty)";
}

std::string Describe(const Child& c) {
  if (WIFSIGNALED(c.status)) return "killed by signal " + std::to_string(WTERMSIG(c.status));
  return "exit code " + std::to_string(WEXITSTATUS(c.status));
}

bool Failed(const Child& c) {
  return !c.running && c.pid > 0 && !(WIFEXITED(c.status) && WEXITSTATUS(c.status) == 0);
}

void Spawn(Child& c) {
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    setpgid(0, 0);  // the terminal's Ctrl-C reaches `vigil launch` only; it stops the set in order
    const int fd = ::open(c.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) dup2(fd, 1), dup2(fd, 2);
    std::vector<char*> argv;
    for (auto& a : c.argv) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    std::fprintf(stderr,
                 "cannot execute %s: %s (build the process executables: bash deploy/build.sh)\n",
                 argv[0], std::strerror(errno));
    _exit(127);
  }
  c.pid = pid;
  c.running = true;
}

int Launch(const std::vector<std::string>& args) {
  cli::ArgParser p("vigil launch",
                   "run a mission as a DDS process set (one process per participant)");
  std::string scenario, variant, out_dir = "out/launch", profile, json_path, external;
  int domain = 17;
  double rate = 0, mission_time = 0, discovery_timeout = 30;
  p.Positional("SCENARIO", "scenario file (JSON)", &scenario);
  p.Option("variant", "central | decentralized (default: the scenario's)", &variant);
  p.Choices("variant", {"central", "decentralized"});
  p.Option("domain", "DDS domain id of this set (0..232); every set on the host needs its own",
           &domain);
  p.Option("out", "output directory (run.vrec, manifest.json, processes.json, logs/)", &out_dir);
  p.Option("rate", "free-running: steps per second of wall clock (0 = lock-step)", &rate);
  p.Option("mission-time", "override runtime.mission_time", &mission_time);
  p.Option("profile", "Fast DDS XML profile (default: the one built next to the executables)",
           &profile);
  p.Option("discovery-timeout", "seconds every process may take to find the others",
           &discovery_timeout);
  p.Option("json", "write the summary as JSON", &json_path);
  p.Option("external",
           "a participant you start yourself (e.g. agent/2: tools/external_agent_example)",
           &external);
  p.Parse(args);
  if (domain < 0 || domain > 232) throw cli::UsageError("--domain: expected 0..232");
  if (!(rate >= 0.0) || !std::isfinite(rate))
    throw cli::UsageError("--rate: expected steps per second >= 0 (0 = lock-step)");
  discovery_timeout =
      cli::PositiveOverride(p, "discovery-timeout", discovery_timeout, discovery_timeout);
  sim::MissionSpec spec = convert::LoadMissionSpec(scenario);
  if (!variant.empty()) sim::ParseVariant(variant, &spec.runtime.variant);
  spec.runtime.mission_time =
      cli::PositiveOverride(p, "mission-time", mission_time, spec.runtime.mission_time);
  if (!profile.empty()) io::RequireXmlFile(profile);
  if (auto e = spec.Validate()) throw io::InputError("--mission-time", *e);
  const std::string bin = ExeDir() + "/../services/bin";
  if (profile.empty()) profile = bin + "/vigil.xml";
  runsum::MakeDirs(out_dir + "/logs");
  const std::string vrec = out_dir + "/run.vrec";
  std::filesystem::remove(vrec);

  std::vector<Child> children;
  bool external_found = external.empty();
  for (const auto& proc : sim::PlanProcesses(spec)) {
    if (proc.name == external) {
      external_found = true;
      continue;
    }
    Child c;
    c.name = proc.name;
    c.argv = {bin + "/vigil-" + sim::RoleName(proc.role),
              "--domain",
              std::to_string(domain),
              "--profile",
              profile,
              "--discovery-timeout",
              std::to_string(discovery_timeout)};
    std::string ids;
    for (auto id : proc.ids) ids += (ids.empty() ? "" : ",") + std::to_string(id);
    switch (proc.role) {
      case sim::Role::kWorld:
        c.argv.insert(c.argv.end(), {"--scenario", scenario, "--variant",
                                     sim::VariantName(spec.runtime.variant)});
        if (mission_time > 0)
          c.argv.insert(c.argv.end(), {"--mission-time", std::to_string(mission_time)});
        if (rate > 0) c.argv.insert(c.argv.end(), {"--rate", std::to_string(rate)});
        break;
      case sim::Role::kSensor:
        c.argv.insert(c.argv.end(), {"--ids", ids});
        break;
      case sim::Role::kAgent:
        c.argv.insert(c.argv.end(), {"--id", ids});
        break;
      case sim::Role::kLogger:
        c.argv.insert(c.argv.end(), {"--out", vrec});
        break;
      case sim::Role::kPlanner:
        break;
    }
    std::string file = proc.name;
    std::replace(file.begin(), file.end(), '/', '_');
    c.log = out_dir + "/logs/" + file + ".log";
    children.push_back(std::move(c));
  }

  if (!external_found)
    throw cli::UsageError("--external: this run has no participant named '" + external + "'");
  g_interrupt = false;
  struct sigaction sa {};
  sa.sa_handler = OnSignal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  const auto start = std::chrono::steady_clock::now();
  nlohmann::json procs = nlohmann::json::array();
  for (auto& c : children) {
    Spawn(c);
    procs.push_back(
        {{"name", c.name}, {"pid", c.pid}, {"command", CommandLine(c.argv)}, {"log", c.log}});
  }
  out::WriteJson(out_dir + "/processes.json", {{"processes", procs}, {"launcher_pid", getpid()}});
  std::cerr << "vigil launch: " << children.size() << " processes on domain " << domain
            << " (logs in " << out_dir << "/logs)\n";
  if (!external.empty())
    std::cerr << "vigil launch: waiting for the external participant " << external << " on domain "
              << domain << "\n";

  Child& world = children.front();
  using Clock = std::chrono::steady_clock;
  std::string first_failure;
  bool forwarded = false;
  Clock::time_point world_done{}, failure_at{};
  bool termed = false, killed = false;
  for (;;) {
    int status = 0;
    pid_t pid;
    while ((pid = waitpid(-1, &status, WNOHANG)) > 0)
      for (auto& c : children)
        if (c.pid == pid) c.running = false, c.status = status;
    const auto now = Clock::now();
    bool any = false;
    for (const auto& c : children) any = any || c.running;
    if (!any) break;
    if (g_interrupt && !forwarded && world.running) {
      kill(world.pid, SIGTERM);  // the world ends the run: final Clock, the logger closes the file
      forwarded = true;
    }
    for (const auto& c : children)
      if (first_failure.empty() && Failed(c) &&
          !(g_interrupt && WIFEXITED(c.status) && WEXITSTATUS(c.status) == 130)) {
        first_failure = c.name;
        failure_at = now;
      }
    if (!world.running && world_done == Clock::time_point{}) world_done = now;
    // A member failed while the world runs: the world notices (liveliness, step timeout) and ends
    // the run itself; if it does not within its step timeout, stop it.
    if (!first_failure.empty() && world.running && !forwarded &&
        now - failure_at >
            std::chrono::duration<double>(spec.runtime.step_timeout + discovery_timeout + 5)) {
      kill(world.pid, SIGTERM);
      forwarded = true;
    }
    const bool ending = world_done != Clock::time_point{};
    if (ending && !termed && now - world_done > std::chrono::seconds(15)) {
      for (const auto& c : children)
        if (c.running) kill(c.pid, SIGTERM);
      termed = true;
    }
    if (ending && !killed && now - world_done > std::chrono::seconds(25)) {
      for (const auto& c : children)
        if (c.running) kill(c.pid, SIGKILL);
      killed = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();

  int code = 0;
  const bool interrupted = g_interrupt.load();
  if (!first_failure.empty()) {
    for (const auto& c : children) {
      if (c.name != first_failure) continue;
      std::cerr << "vigil launch: process " << c.name << " failed (" << Describe(c)
                << "): " << LastLine(c.log) << "\n  log: " << c.log << "\n";
    }
    if (first_failure != "world" && Failed(world))
      std::cerr << "vigil launch: world: " << LastLine(world.log) << "\n";
    code = 1;
  } else if (interrupted) {
    code = 130;
  }
  nlohmann::json summary = {{"success", false}};
  pb::RecordingHeader header;
  if (std::filesystem::exists(vrec)) {
    try {
      const auto rec = io::ReadRecording(vrec);
      header = rec.header;
      const auto rspec = runsum::SpecOfRecording(rec, vrec);
      const auto metrics = runsum::MetricsOfRecording(rec, rspec);
      const runsum::Timing timing{wall, metrics.steps, runsum::SteppingSeconds(rec)};
      runsum::PrintSummary(std::cout, rspec, metrics, rec, timing);
      summary = runsum::SummaryJson(rspec, metrics, rec, timing);
      summary["success"] = code == 0 && rec.has_end && rec.end.reason() == "completed" &&
                           metrics.missed_deadlines == 0;
      std::cout << "recording: " << vrec << "\n";
    } catch (const std::exception& e) {
      std::cerr << "vigil launch: the recording is unreadable: " << e.what() << "\n";
      code = code ? code : 1;
    }
  } else {
    std::cerr << "vigil launch: no recording was written (the logger did not start)\n";
    code = code ? code : 1;
  }
  summary["failed_process"] = first_failure;
  summary["interrupted"] = interrupted;
  std::vector<std::pair<std::string, std::string>> cmds;
  for (const auto& c : children) cmds.emplace_back(c.name, CommandLine(c.argv));
  if (header.scenario_sha256().empty()) header.set_variant(sim::VariantName(spec.runtime.variant));
  runsum::WriteManifest(out_dir, scenario, header, cmds, summary);
  if (!json_path.empty()) out::WriteJson(json_path, summary);
  return code;
}

}  // namespace
VIGIL_COMMAND("launch", "run a mission as a DDS process set, write a recording", &Launch);
}  // namespace vigil::cmd
