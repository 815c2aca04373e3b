// `vigil sweep`: the Monte Carlo of seed §3.3.7 (capture index against search depth for three
// cost configurations), and the dispatch to its sub-commands `merge`, `replay` and `bench`
// (tools/vigil/cmd_sweep.h, one file each).
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include "services/convert/pursuit_convert.h"
#include "services/convert/runtime_convert.h"
#include "services/os/scoped_interrupt.h"
#include "sim/pursuit/pursuit_sweep.h"
#include "tools/common/cli.h"
#include "tools/common/output.h"
#include "tools/common/progress.h"
#include "tools/vigil/cmd_sweep.h"
#include "tools/vigil/command.h"

namespace vigil::cmd {
namespace {

using sim::SweepRow;

std::vector<std::pair<double, double>> ParseCosts(const std::string& text, double t_mission) {
  if (text == "seed") return {{1.0, t_mission}, {t_mission, 1.0}, {t_mission * t_mission, 1.0}};
  std::vector<std::pair<double, double>> costs;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto colon = item.find(':');
    if (colon == std::string::npos)
      throw cli::UsageError("--costs: expected 'seed' or BETA:GAMMA,... got '" + item + "'");
    const double b = cli::ParseDouble(item.substr(0, colon), "--costs beta");
    const double g = cli::ParseDouble(item.substr(colon + 1), "--costs gamma");
    if (!(b > 0) || !(g > 0)) throw cli::UsageError("--costs: beta and gamma must be > 0");
    costs.emplace_back(b, g);
  }
  if (costs.empty()) throw cli::UsageError("--costs: expected at least one BETA:GAMMA pair");
  return costs;
}

std::string Stem(const std::string& path) {
  auto slash = path.find_last_of('/');
  std::string f = slash == std::string::npos ? path : path.substr(slash + 1);
  auto dot = f.rfind('.');
  return dot == std::string::npos ? f : f.substr(0, dot);
}

int RunSweepCommand(const std::vector<std::string>& args) {
  if (!args.empty() && args[0] == "merge") return sweep::Merge({args.begin() + 1, args.end()});
  if (!args.empty() && args[0] == "replay") return sweep::Replay({args.begin() + 1, args.end()});
  if (!args.empty() && args[0] == "bench") return sweep::Bench({args.begin() + 1, args.end()});
  std::string scenario, planner = "action", costs = "seed", out_dir, shard = "1/1", json, plot_path,
                        runtime;
  std::vector<double> depths;
  int runs = 80;
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::uint64_t seed = 1;
  bool quiet = false;
  cli::ArgParser p(
      "vigil sweep",
      "Monte Carlo of seed Section 3.3.7: capture index against search depth, one line per cost "
      "configuration (sub-commands: `vigil sweep merge`, `vigil sweep replay`, `vigil sweep "
      "bench`)");
  p.Positional("SCENARIO", "pursuit scenario file (JSON, e.g. sim/scenarios/pursuit-A2.json)",
               &scenario);
  sweep::AddPlannerOption(p, &planner);
  p.Option("depths", "search depths t_search, comma-separated (required)", &depths);
  p.Option("costs", "'seed' = (1,t_m),(t_m,1),(t_m^2,1), or BETA:GAMMA,...", &costs);
  p.Option("runs", "missions per point", &runs);
  p.Option("jobs", "threads", &jobs);
  p.Option("seed", "master seed; run r uses DeriveSeed(seed, r)", &seed);
  p.Option("out", "output directory (runs.csv, summary.csv, capture_index.png)", &out_dir);
  p.Option("shard", "K/N: run only the jobs with index % N == K-1", &shard);
  p.Option("json", "write the summary as JSON", &json);
  p.Option("plot", "plot file (.png or .svg) instead of DIR/capture_index.png", &plot_path);
  p.Option("runtime",
           "central|decentralized: fly each mission on the runtime's components in one process "
           "(the planner's authority, or a replica in every agent) instead of the event-driven "
           "loop",
           &runtime);
  p.Switch("quiet", "no progress line", &quiet);
  p.Parse(args);
  sim::Variant variant = sim::Variant::kCentral;
  if (!runtime.empty() && !sim::ParseVariant(runtime, &variant))
    throw cli::UsageError("--runtime: expected central or decentralized, got '" + runtime + "'");
  if (depths.empty())
    throw cli::UsageError("--depths: expected a comma-separated list of search depths > 0");
  for (double d : depths) {
    if (!(d > 0))
      throw cli::UsageError("--depths: every depth must be > 0, got " + io::ExactNum(d));
  }
  if (runs < 1) throw cli::UsageError("--runs: expected an integer >= 1");
  if (jobs < 1) throw cli::UsageError("--jobs: expected an integer >= 1");
  int shard_k = 1, shard_n = 1;
  {
    const auto slash = shard.find('/');
    if (slash == std::string::npos)
      throw cli::UsageError("--shard: expected K/N, got '" + shard + "'");
    shard_k = static_cast<int>(cli::ParseInteger(shard.substr(0, slash), "--shard K"));
    shard_n = static_cast<int>(cli::ParseInteger(shard.substr(slash + 1), "--shard N"));
    if (shard_n < 1 || shard_k < 1 || shard_k > shard_n)
      throw cli::UsageError("--shard: expected 1 <= K <= N, got '" + shard + "'");
  }
  sweep::EnsureOutDir(out_dir);
  auto sc = convert::LoadPursuitScenario(scenario);
  sim::SweepSpec spec;
  spec.problem = sc.problem;
  spec.planner = sweep::ParsePlanner(planner);
  spec.depths = depths;
  spec.costs = ParseCosts(costs, sc.problem.mission_time);
  spec.runs = runs;
  spec.seed = seed;
  spec.shard_index = shard_k - 1;
  spec.shard_count = shard_n;
  spec.planner_work_limit = sc.planner_work_limit;
  spec.planner_seconds = sc.planner_time_limit;
  if (!runtime.empty()) {
    auto mission = convert::LoadMissionSpec(scenario);
    mission.runtime.variant = variant;
    spec.runtime = std::make_shared<const sim::MissionSpec>(std::move(mission));
    planner += "@" + runtime;  // the label of the rows and the plot's curve
  }
  const std::size_t all = depths.size() * spec.costs.size() * static_cast<std::size_t>(runs);
  const std::size_t mine =
      (all + static_cast<std::size_t>(shard_n - shard_k)) / static_cast<std::size_t>(shard_n);
  Progress progress("sweep " + Stem(scenario) + " " + planner, mine, quiet);
  std::vector<SweepRow> rows;
  {
    const ScopedInterrupt ctrl_c;
    rows = sim::RunSweep(
        spec, jobs, [&] { progress.Add(); }, ScopedInterrupt::flag());
    progress.Finish();
    if (ctrl_c.interrupted()) {
      // A partial table would pass for a shard: nothing is written.
      std::cerr << "vigil sweep: interrupted after " << rows.size() << " of " << mine
                << " runs; nothing written\n";
      return kInterruptedExit;
    }
  }
  std::vector<io::SweepTableRow> csv;
  for (const auto& r : rows) csv.push_back({Stem(scenario), planner, r});
  const auto points = sweep::WriteOutputs(out_dir, csv, plot_path);
  const double secs = progress.ElapsedSeconds();
  std::printf("%zu runs in %.1f s (%.2f runs/s on %d threads) -> %s/runs.csv\n", rows.size(), secs,
              secs > 0 ? static_cast<double>(rows.size()) / secs : 0.0, jobs, out_dir.c_str());
  for (const auto& pt : points) {
    std::printf("  depth %-6g beta %-6g gamma %-6g capture index %+.3f +/- %.3f (n=%d)\n",
                pt["depth"].get<double>(), pt["beta"].get<double>(), pt["gamma"].get<double>(),
                pt["mean_capture_index"].get<double>(), pt["ci95"].get<double>(),
                pt["runs"].get<int>());
  }
  if (!json.empty()) {
    out::WriteJson(json, {{"success", true},
                          {"scenario", scenario},
                          {"planner", planner},
                          {"runs", rows.size()},
                          {"seconds", secs},
                          {"jobs", jobs},
                          {"shard", shard},
                          {"points", points}});
  }
  return 0;
}

VIGIL_COMMAND("sweep",
              "Monte Carlo of the pursuit mission (seed 3.3.7): capture index vs search depth",
              &RunSweepCommand);

}  // namespace
}  // namespace vigil::cmd
