// `vigil chaos SCENARIO --runs N --seed S`: N DDS process sets, each with a seeded random schedule
// of 1-3 faults (kill, pause, kill and restart any participant but the world), each compared with
// the in-process run of the same schedule; prints what survived and what was left behind.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <regex>

#include "services/convert/runtime_convert.h"
#include "services/io/input_error.h"
#include "services/io/record_codec.h"
#include "services/io/recording.h"
#include "sim/chaos_schedule.h"
#include "sim/in_process_runner.h"
#include "sim/lockstep.h"
#include "sim/process_plan.h"
#include "tools/common/cli.h"
#include "tools/common/output.h"
#include "tools/common/run_summary.h"
#include "tools/vigil/command.h"
#include "tools/vigil/shm_cleanup.h"

namespace vigil::cmd {
namespace {

std::string FaultsText(const std::vector<sim::FaultSpec>& faults) {
  std::string s;
  for (const auto& f : faults) {
    s += (s.empty() ? "" : ",") + std::to_string(f.step) + ":" + f.participant + ":" +
         sim::FaultKindName(f.kind);
    if (f.kind == sim::FaultKind::kPause) s += ":" + PrintNumber(std::round(f.seconds * 100) / 100);
  }
  return s;
}

// Runs `argv` with stdout and stderr to files; returns its exit code (128 + signal if killed).
int RunTo(const std::vector<std::string>& argv, const std::string& out, const std::string& err) {
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    if (!std::freopen(out.c_str(), "w", stdout) || !std::freopen(err.c_str(), "w", stderr))
      _exit(127);
    std::vector<char*> a;
    for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    execv(a[0], a.data());
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Records of `want` missing from `have` (wall stamps ignored), as a multiset difference.
std::size_t Missing(const io::Recording& want, const io::Recording& have) {
  std::map<std::string, long> count;
  for (const auto& r : have.records) ++count[io::Deterministic(r).SerializeAsString()];
  std::size_t missing = 0;
  for (const auto& r : want.records)
    if (--count[io::Deterministic(r).SerializeAsString()] < 0) ++missing;
  return missing;
}

struct RunRow {
  std::string variant;
  int run = 0;
  std::string faults;
  int launch_exit = -1;
  bool completed = false, equal = false;
  std::size_t samples_lost = 0, extra = 0, leftover_procs = 0, leftover_shm = 0;
  std::vector<double> detect_ms;
};

double Median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int Chaos(const std::vector<std::string>& args) {
  cli::ArgParser p("vigil chaos",
                   "DDS runs with seeded random faults, each compared with its in-process twin");
  std::string scenario, variants = "scenario", out_dir = "out/chaos", profile, json_path;
  int runs = 10, domain = 60;
  std::uint64_t seed = 1;
  double mission_time = 0;
  p.Positional("SCENARIO", "scenario file (JSON)", &scenario);
  p.Option("runs", "DDS runs per variant", &runs);
  p.Option("seed", "master seed of the fault schedules (run i uses stream i)", &seed);
  p.Option("variant", "central | decentralized | both (default: the scenario's)", &variants);
  p.Option("mission-time", "override runtime.mission_time (shorter runs, same faults' shape)",
           &mission_time);
  p.Option("domain", "DDS domain id of the runs (one set at a time)", &domain);
  p.Option("out", "output directory (one folder per run, chaos.csv)", &out_dir);
  p.Option("profile", "Fast DDS XML profile (default: the one built next to the executables)",
           &profile);
  p.Option("json", "write the table as JSON", &json_path);
  p.Parse(args);
  if (runs < 1) throw cli::UsageError("--runs: expected a count >= 1");
  sim::MissionSpec base = convert::LoadMissionSpec(scenario);
  if (mission_time > 0) base.runtime.mission_time = mission_time;
  if (auto e = base.Validate()) throw io::InputError("--mission-time", *e);
  std::vector<sim::Variant> list;
  if (variants == "both")
    list = {sim::Variant::kCentral, sim::Variant::kDecentralized};
  else if (variants == "scenario")
    list = {base.runtime.variant};
  else if (sim::Variant v; sim::ParseVariant(variants, &v))
    list = {v};
  else
    throw cli::UsageError("--variant: expected central, decentralized or both, got " + variants);
  std::error_code ec;
  const std::string self = std::filesystem::read_symlink("/proc/self/exe", ec).string();
  runsum::MakeDirs(out_dir);
  std::vector<RunRow> rows;
  const auto started = std::chrono::steady_clock::now();
  for (const auto variant : list) {
    sim::MissionSpec spec = base;
    spec.runtime.variant = variant;
    for (int i = 0; i < runs; ++i) {
      RunRow row;
      row.variant = sim::VariantName(variant);
      row.run = i;
      spec.runtime.faults = sim::RandomFaults(spec, seed, static_cast<std::uint64_t>(i));
      row.faults = FaultsText(spec.runtime.faults);
      const std::string dir = out_dir + "/" + row.variant + "-" + std::to_string(i);
      runsum::MakeDirs(dir);
      const auto shm_before = shm::Snapshot();
      std::vector<std::string> argv{self,
                                    "launch",
                                    scenario,
                                    "--variant",
                                    row.variant,
                                    "--domain",
                                    std::to_string(domain),
                                    "--out",
                                    dir,
                                    "--fault",
                                    row.faults,
                                    "--discovery-timeout",
                                    "60",
                                    "--mission-time",
                                    PrintNumber(spec.runtime.mission_time)};
      if (!profile.empty()) argv.insert(argv.end(), {"--profile", profile});
      row.launch_exit = RunTo(argv, dir + "/launch.out", dir + "/launch.err");
      // What the set left behind: processes still alive, /dev/shm entries.
      try {
        const auto procs = nlohmann::json::parse(std::ifstream(dir + "/processes.json"));
        for (const auto& pr : procs["processes"]) {
          const int pid = pr["pid"].get<int>();
          if (kill(pid, 0) == 0) {
            ++row.leftover_procs;
            kill(pid, SIGKILL);
          }
        }
      } catch (const std::exception&) {
      }
      for (const auto& n : shm::Snapshot()) row.leftover_shm += !shm_before.count(n);
      // The in-process twin of the same schedule.
      std::string json_text;
      convert::LoadMissionSpec(scenario, &json_text);
      std::vector<std::string> names;
      for (const auto& proc : sim::PlanProcesses(spec)) names.push_back(proc.name);
      {
        io::RecordingWriter w(
            dir + "/inproc.vrec",
            io::MakeRecordingHeader(spec, json_text, "in-process", names, out::BuildRevision()));
        sim::RunInProcess(spec, &w, nullptr);
      }
      const auto twin = io::ReadRecording(dir + "/inproc.vrec");
      if (std::filesystem::exists(dir + "/run.vrec")) {
        const auto rec = io::ReadRecording(dir + "/run.vrec");
        row.completed = row.launch_exit == 0 && rec.has_end && rec.end.reason() == "completed";
        row.samples_lost = Missing(twin, rec);
        row.extra = Missing(rec, twin);
      } else {
        row.samples_lost = twin.records.size();
      }
      row.equal = row.samples_lost == 0 && row.extra == 0;
      // How soon the world knew of each death (the launcher's report, from kill to receipt).
      std::ifstream log(dir + "/logs/world.log");
      const std::regex known("known ([0-9.]+) ms after");
      for (std::string line; std::getline(log, line);)
        if (std::smatch m; std::regex_search(line, m, known))
          row.detect_ms.push_back(std::stod(m[1]));
      std::cerr
          << "chaos " << row.variant << " " << i + 1 << "/" << runs << ": "
          << (row.completed ? "completed" : "FAILED (exit " + std::to_string(row.launch_exit) + ")")
          << (row.equal ? ", equal to its twin"
                        : ", " + std::to_string(row.samples_lost) + " samples lost, " +
                              std::to_string(row.extra) + " extra")
          << "  [" << row.faults << "]  "
          << static_cast<int>(
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count())
          << " s\n";
      rows.push_back(row);
    }
  }
  // The table, one line per variant.
  std::ofstream csv(out_dir + "/chaos.csv");
  csv << "variant,run,faults,launch_exit,completed,equal,samples_lost,extra,leftover_procs,"
         "leftover_shm,detect_ms\n";
  nlohmann::json j = nlohmann::json::array();
  std::cout << "variant        runs  completed  faults  survived  samples_lost  leftover_procs  "
               "leftover_shm  detect_median_ms\n";
  for (const auto variant : list) {
    const std::string v = sim::VariantName(variant);
    std::size_t n = 0, done = 0, faults = 0, survived = 0, lost = 0, procs = 0, shm_left = 0;
    std::vector<double> detect;
    for (const auto& r : rows) {
      if (r.variant != v) continue;
      const std::size_t f =
          r.faults.empty() ? 0 : std::count(r.faults.begin(), r.faults.end(), ',') + 1;
      ++n, done += r.completed, faults += f, survived += r.completed ? f : 0;
      lost += r.samples_lost, procs += r.leftover_procs, shm_left += r.leftover_shm;
      detect.insert(detect.end(), r.detect_ms.begin(), r.detect_ms.end());
      std::string d;
      for (double x : r.detect_ms) d += (d.empty() ? "" : " ") + PrintNumber(x);
      csv << v << "," << r.run << ",\"" << r.faults << "\"," << r.launch_exit << "," << r.completed
          << "," << r.equal << "," << r.samples_lost << "," << r.extra << "," << r.leftover_procs
          << "," << r.leftover_shm << ",\"" << d << "\"\n";
    }
    std::printf("%-13s %5zu %10zu %7zu %9zu %13zu %15zu %13zu %17.1f\n", v.c_str(), n, done, faults,
                survived, lost, procs, shm_left, Median(detect));
    j.push_back({{"variant", v},
                 {"runs", n},
                 {"completed", done},
                 {"faults", faults},
                 {"faults_survived", survived},
                 {"samples_lost", lost},
                 {"leftover_processes", procs},
                 {"leftover_shm", shm_left},
                 {"detect_median_ms", std::isnan(Median(detect)) ? -1.0 : Median(detect)}});
  }
  std::cout << "per run: " << out_dir << "/chaos.csv\n";
  if (!json_path.empty()) out::WriteJson(json_path, {{"success", true}, {"variants", j}});
  for (const auto& r : rows)
    if (!r.completed || !r.equal || r.leftover_procs || r.leftover_shm) return 1;
  return 0;
}

}  // namespace
VIGIL_COMMAND("chaos", "DDS runs with seeded random faults against their in-process twins", &Chaos);
}  // namespace vigil::cmd
