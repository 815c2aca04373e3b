// `vigil sweep`: the Monte Carlo of seed §3.3.7 (capture index against search depth for three
// cost configurations), `vigil sweep merge` (joins shard CSVs) and `vigil sweep replay` (one run
// alone, by the seed printed in the CSV).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

#include "core/pursuit/planner.h"
#include "services/convert/pursuit_convert.h"
#include "services/io/input_error.h"
#include "services/io/json_message.h"
#include "sim/monte_carlo.h"
#include "sim/pursuit/pursuit_sweep.h"
#include "tools/common/cli.h"
#include "services/os/scoped_interrupt.h"
#include "tools/common/number_format.h"
#include "tools/common/output.h"
#include "tools/common/plot.h"
#include "tools/common/progress.h"
#include "tools/vigil/command.h"

namespace vigil::cmd {
namespace {

using sim::SweepRow;

const char* kHeader =
    "scenario,planner,depth,beta,gamma,run,seed,intruders,captured,lost,capture_index,"
    "missed_deadline_integral,idleness_mean,idleness_max,fuel_used,decisions,planner_median_s,"
    "planner_p95_s,planner_max_s,planner_stopped";

struct CsvRow {
  std::string scenario, planner;
  SweepRow row;
};

std::string FormatRow(const CsvRow& c) {
  const auto& m = c.row.metrics;
  double idle_mean = 0, idle_max = 0;
  for (double v : m.idleness_mean) idle_mean += v / static_cast<double>(m.idleness_mean.size());
  for (double v : m.idleness_max) idle_max = std::max(idle_max, v);
  std::ostringstream s;
  s << c.scenario << ',' << c.planner << ',' << ExactNum(c.row.point.depth) << ','
    << ExactNum(c.row.point.beta) << ',' << ExactNum(c.row.point.gamma) << ',' << c.row.run << ','
    << c.row.seed << ',' << m.intruders << ',' << m.captured << ',' << m.lost << ','
    << ExactNum(m.capture_index) << ',' << ExactNum(m.missed_deadline_integral) << ','
    << ExactNum(idle_mean) << ',' << ExactNum(idle_max) << ',' << ExactNum(m.fuel_used) << ','
    << m.decisions << ',' << ExactNum(m.planner_seconds_median) << ','
    << ExactNum(m.planner_seconds_p95) << ',' << ExactNum(m.planner_seconds_max) << ','
    << m.planner_stopped;
  return s.str();
}

std::vector<CsvRow> ReadCsv(const std::string& path) {
  std::istringstream in(io::ReadFile(path));
  std::string line;
  if (!std::getline(in, line) || line != kHeader)
    throw io::InputError(path, "header", "expected the header of `vigil sweep` runs.csv");
  std::vector<CsvRow> rows;
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) f.push_back(cell);
    const std::string where = "line " + std::to_string(number);
    if (f.size() != 20)
      throw io::InputError(path, where,
                           "expected 20 comma-separated fields, got " + std::to_string(f.size()));
    try {
      CsvRow c;
      c.scenario = f[0];
      c.planner = f[1];
      c.row.point = {std::stod(f[2]), std::stod(f[3]), std::stod(f[4])};
      c.row.run = std::stoi(f[5]);
      c.row.seed = std::stoull(f[6]);
      auto& m = c.row.metrics;
      m.intruders = std::stoi(f[7]);
      m.captured = std::stoi(f[8]);
      m.lost = std::stoi(f[9]);
      m.capture_index = std::stod(f[10]);
      m.missed_deadline_integral = std::stod(f[11]);
      m.idleness_mean = {std::stod(f[12])};
      m.idleness_max = {std::stod(f[13])};
      m.fuel_used = std::stod(f[14]);
      m.decisions = std::stoi(f[15]);
      m.planner_seconds_median = std::stod(f[16]);
      m.planner_seconds_p95 = std::stod(f[17]);
      m.planner_seconds_max = std::stod(f[18]);
      m.planner_stopped = std::stoi(f[19]);
      rows.push_back(std::move(c));
    } catch (const std::exception&) {
      throw io::InputError(path, where, "expected numbers in the numeric columns");
    }
  }
  return rows;
}

bool RowLess(const CsvRow& a, const CsvRow& b) {
  const auto& x = a.row.point;
  const auto& y = b.row.point;
  if (x.depth != y.depth) return x.depth < y.depth;
  if (x.beta != y.beta) return x.beta < y.beta;
  if (x.gamma != y.gamma) return x.gamma < y.gamma;
  return a.row.run < b.row.run;
}

/// Writes runs.csv, summary.csv and capture_index.png into `dir`; returns the summary as JSON.
nlohmann::json WriteOutputs(const std::string& dir, std::vector<CsvRow> rows,
                            const std::string& plot_path) {
  std::sort(rows.begin(), rows.end(), RowLess);
  std::string csv = std::string(kHeader) + "\n";
  std::vector<SweepRow> plain;
  for (const auto& r : rows) {
    csv += FormatRow(r) + "\n";
    plain.push_back(r.row);
  }
  out::WriteText(dir + "/runs.csv", csv);
  const auto summary = sim::SummarizeSweep(plain);
  std::string s = "depth,beta,gamma,runs,mean_capture_index,sd,ci95\n";
  nlohmann::json points = nlohmann::json::array();
  std::map<std::pair<double, double>, plot::Series> lines;
  for (const auto& p : summary) {
    s += ExactNum(p.point.depth) + "," + ExactNum(p.point.beta) + "," + ExactNum(p.point.gamma) +
         "," + std::to_string(p.runs) + "," + ExactNum(p.mean) + "," + ExactNum(p.sd) + "," +
         ExactNum(p.ci95) + "\n";
    points.push_back({{"depth", p.point.depth},
                      {"beta", p.point.beta},
                      {"gamma", p.point.gamma},
                      {"runs", p.runs},
                      {"mean_capture_index", p.mean},
                      {"sd", p.sd},
                      {"ci95", p.ci95}});
    auto& se = lines[{p.point.beta, p.point.gamma}];
    se.title = "(beta, gamma) = (" + ExactNum(p.point.beta) + ", " + ExactNum(p.point.gamma) + ")";
    se.style = plot::Style::kErrorBars;
    se.x.push_back(p.point.depth);
    se.y.push_back(p.mean);
    se.err.push_back(p.ci95);
  }
  out::WriteText(dir + "/summary.csv", s);
  plot::Figure fig;
  plot::Panel panel;
  const std::string who = rows.empty() ? "" : rows.front().scenario + ", " + rows.front().planner;
  panel.title = "Mean capture index, 95% CI (" + who + ")";
  panel.xlabel = "search depth t_search";
  panel.ylabel = "capture index";
  panel.legend = "bottom right";
  int dash = 0;
  for (auto& [key, se] : lines) {
    se.dashed = (dash++ % 2) == 1;
    panel.series.push_back(se);
  }
  fig.AddPanel(panel);
  fig.SetPanelSize(900, 550);
  fig.Save(plot_path.empty() ? dir + "/capture_index.png" : plot_path);
  return points;
}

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

pursuit::PlannerKind ParsePlanner(const std::string& s) {
  return s == "local" ? pursuit::PlannerKind::kLocal : pursuit::PlannerKind::kAction;
}

std::string Stem(const std::string& path) {
  auto slash = path.find_last_of('/');
  std::string f = slash == std::string::npos ? path : path.substr(slash + 1);
  auto dot = f.rfind('.');
  return dot == std::string::npos ? f : f.substr(0, dot);
}

void EnsureDir(const std::string& dir) {
  if (dir.empty()) throw cli::UsageError("--out DIR is required");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create directory " + dir + ": " + ec.message());
}

int Merge(const std::vector<std::string>& args) {
  std::string out_dir, json, plot_path;
  std::vector<std::string> files;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--help" || args[i] == "-h") {
      std::printf(
          "usage: vigil sweep merge --out DIR [--json FILE] [--plot FILE] SHARD.csv...\n"
          "  joins the runs.csv files of the shards of one sweep into DIR/runs.csv, summary.csv\n"
          "  and capture_index.png (or --plot FILE); a run present twice is an error.\n");
      return 0;
    }
    auto value = [&](std::string* out) {
      if (i + 1 >= args.size()) throw cli::UsageError(args[i] + " needs a value");
      *out = args[++i];
    };
    if (args[i] == "--out")
      value(&out_dir);
    else if (args[i] == "--json")
      value(&json);
    else if (args[i] == "--plot")
      value(&plot_path);
    else if (args[i].rfind("--", 0) == 0)
      throw cli::UsageError("unknown option " + args[i]);
    else
      files.push_back(args[i]);
  }
  if (files.empty()) throw cli::UsageError("missing argument SHARD.csv (one or more)");
  std::vector<CsvRow> rows;
  for (const auto& f : files) {
    auto part = ReadCsv(f);
    rows.insert(rows.end(), part.begin(), part.end());
  }
  std::sort(rows.begin(), rows.end(), RowLess);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (!RowLess(rows[i - 1], rows[i])) {
      throw io::InputError(files.front(), "run",
                           "each (depth, beta, gamma, run) once across the shards; run " +
                               std::to_string(rows[i].row.run) + " appears twice");
    }
    if (rows[i].scenario != rows[0].scenario || rows[i].planner != rows[0].planner) {
      throw io::InputError(files.front(), "scenario",
                           "shards of one sweep (same scenario and planner)");
    }
  }
  EnsureDir(out_dir);
  auto points = WriteOutputs(out_dir, rows, plot_path);
  std::printf("merged %zu runs from %zu files into %s/runs.csv\n", rows.size(), files.size(),
              out_dir.c_str());
  if (!json.empty())
    out::WriteJson(json, {{"success", true}, {"runs", rows.size()}, {"points", points}});
  return 0;
}

int Replay(const std::vector<std::string>& args) {
  std::string scenario, planner = "action", json;
  double depth = 0, beta = 0, gamma = 0;
  std::uint64_t seed = 1;
  bool trace = false;
  cli::ArgParser p("vigil sweep replay",
                   "replays one run of a sweep (seed from runs.csv) and prints its metrics");
  p.Positional("SCENARIO", "pursuit scenario file (JSON)", &scenario);
  p.Option("planner", "action (mobileAgentsAction) or local (localSearch)", &planner);
  p.Choices("planner", {"action", "local"});
  p.Option("depth", "search depth t_search (default: the scenario's)", &depth);
  p.Option("beta", "cost of not capturing (default: the scenario's)", &beta);
  p.Option("gamma", "cost of missed deadlines (default: the scenario's)", &gamma);
  p.Option("seed", "the run's seed (column `seed` of runs.csv)", &seed);
  p.Option("json", "write the metrics as JSON", &json);
  p.Switch("trace", "print every decision and intruder event", &trace);
  p.Parse(args);
  auto sc = convert::LoadPursuitScenario(scenario);
  sim::SweepPoint point{depth > 0 ? depth : sc.problem.search_depth,
                        beta > 0 ? beta : sc.problem.beta, gamma > 0 ? gamma : sc.problem.gamma};
  const auto problem = sim::PointProblem(sc.problem, point);
  sim::PursuitMissionConfig config;
  config.planner = ParsePlanner(planner);
  config.seed = seed;
  config.planner_work_limit = sc.planner_work_limit;
  config.planner_seconds = sc.planner_time_limit;
  config.keep_trace = trace;
  const auto result = sim::RunPursuitMission(problem, config);
  const auto& m = result.metrics;
  if (trace) {
    std::size_t e = 0;
    for (const auto& d : result.decisions) {
      for (; e < result.events.size() && result.events[e].time <= d.time; ++e) {
        const auto& ev = result.events[e];
        std::printf("t=%8.4f intruder %d %-8s node %s (speed %.3f)\n", ev.time, ev.intruder,
                    pursuit::IntruderEventName(ev.kind),
                    std::to_string(sc.stationary_ids[static_cast<std::size_t>(ev.node)]).c_str(),
                    ev.speed);
      }
      std::printf("t=%8.4f decide:", d.time);
      for (int a : d.action)
        std::printf(
            " %s",
            a < 0 ? "-" : std::to_string(sc.stationary_ids[static_cast<std::size_t>(a)]).c_str());
      std::printf("  (%zu paths, %s, %.2f ms)\n", d.intruder_paths,
                  std::string(SolveStatusName(d.status)).c_str(), 1e3 * d.seconds);
    }
  }
  std::printf("intruders %d captured %d lost %d capture index %.4f\n", m.intruders, m.captured,
              m.lost, m.capture_index);
  std::printf(
      "missed-deadline integral %.4f, fuel used %.4f, decisions %d, planner median %.3f ms p95 "
      "%.3f ms\n",
      m.missed_deadline_integral, m.fuel_used, m.decisions, 1e3 * m.planner_seconds_median,
      1e3 * m.planner_seconds_p95);
  std::printf("idleness per stationary agent (mean/max):");
  for (std::size_t i = 0; i < m.idleness_mean.size(); ++i) {
    std::printf(" %u:%.2f/%.2f", sc.stationary_ids[i], m.idleness_mean[i], m.idleness_max[i]);
  }
  std::printf("\n");
  if (!json.empty()) {
    nlohmann::json idle = nlohmann::json::array();
    for (std::size_t i = 0; i < m.idleness_mean.size(); ++i) {
      idle.push_back(
          {{"id", sc.stationary_ids[i]}, {"mean", m.idleness_mean[i]}, {"max", m.idleness_max[i]}});
    }
    out::WriteJson(json, {{"success", true},
                          {"seed", seed},
                          {"planner", planner},
                          {"depth", point.depth},
                          {"beta", point.beta},
                          {"gamma", point.gamma},
                          {"intruders", m.intruders},
                          {"captured", m.captured},
                          {"lost", m.lost},
                          {"capture_index", m.capture_index},
                          {"missed_deadline_integral", m.missed_deadline_integral},
                          {"idleness", idle},
                          {"fuel_used", m.fuel_used},
                          {"decisions", m.decisions},
                          {"planner_seconds_median", m.planner_seconds_median},
                          {"planner_seconds_p95", m.planner_seconds_p95}});
  }
  return 0;
}

// `vigil sweep bench`: planner time per decision against search depth (median, p95 over the
// decisions of `runs` missions) for both planners, and the deepest exhaustive search within 1 s.
int Bench(const std::vector<std::string>& args) {
  std::string scenario, json;
  std::vector<double> depths = {0.3, 0.6, 0.9, 1.2, 1.5};
  int runs = 3;
  std::uint64_t seed = 1;
  double budget = 1.0;
  cli::ArgParser p("vigil sweep bench",
                   "prints planner time per decision against search depth for both planners");
  p.Positional("SCENARIO", "pursuit scenario file (JSON)", &scenario);
  p.Option("depths", "search depths", &depths);
  p.Option("runs", "missions per planner and depth", &runs);
  p.Option("seed", "master seed", &seed);
  p.Option("budget", "seconds for the deepest-search probe", &budget);
  p.Option("json", "write the table as JSON", &json);
  p.Parse(args);
  if (runs < 1) throw cli::UsageError("--runs: expected an integer >= 1");
  auto sc = convert::LoadPursuitScenario(scenario);
  nlohmann::json rows = nlohmann::json::array();
  std::printf("%-8s %-7s %10s %10s %10s %9s\n", "planner", "depth", "median_ms", "p95_ms", "max_ms",
              "decisions");
  for (const char* planner : {"action", "local"}) {
    for (double d : depths) {
      std::vector<double> secs;
      for (int r = 0; r < runs; ++r) {
        sim::PursuitMissionConfig config;
        config.planner = ParsePlanner(planner);
        config.seed = sim::SweepRunSeed(seed, r);
        config.keep_trace = true;
        auto problem = sc.problem;
        problem.search_depth = d;
        for (const auto& dec : sim::RunPursuitMission(problem, config).decisions)
          secs.push_back(dec.seconds);
      }
      const double med = sim::Quantile(secs, 0.5), p95 = sim::Quantile(secs, 0.95),
                   mx = sim::Quantile(secs, 1.0);
      std::printf("%-8s %-7g %10.3f %10.3f %10.3f %9zu\n", planner, d, 1e3 * med, 1e3 * p95,
                  1e3 * mx, secs.size());
      rows.push_back({{"planner", planner},
                      {"depth", d},
                      {"median_s", med},
                      {"p95_s", p95},
                      {"max_s", mx},
                      {"decisions", secs.size()}});
    }
  }
  // Deepest complete exhaustive search within the budget, from the first decision of a mission
  // (every agent idle at the base, the intruder just detected at the first stationary agent).
  pursuit::PlanRequest request;
  request.state = pursuit::InitialState(sc.problem);
  request.latest = {0, 0.0};
  double deepest = 0.0, deepest_s = 0.0;
  for (double d = 0.1;; d += 0.1) {
    auto problem = sc.problem;
    problem.search_depth = d;
    const auto r = pursuit::Solve({problem, request}, {.planner = pursuit::PlannerKind::kAction},
                                  StopCondition::AfterSeconds(budget));
    if (r.status != SolveStatus::kOptimal) break;
    deepest = d;
    deepest_s = r.stats.wall_seconds;
    if (d > 100) break;
  }
  std::printf(
      "deepest exhaustive search within %.2f s (first decision): t_search = %.1f (%.3f s)\n",
      budget, deepest, deepest_s);
  if (!json.empty()) {
    out::WriteJson(json, {{"success", true},
                          {"scenario", scenario},
                          {"rows", rows},
                          {"deepest_within_budget", deepest},
                          {"budget_s", budget}});
  }
  return 0;
}

int RunSweepCommand(const std::vector<std::string>& args) {
  if (!args.empty() && args[0] == "merge") return Merge({args.begin() + 1, args.end()});
  if (!args.empty() && args[0] == "replay") return Replay({args.begin() + 1, args.end()});
  if (!args.empty() && args[0] == "bench") return Bench({args.begin() + 1, args.end()});
  std::string scenario, planner = "action", costs = "seed", out_dir, shard = "1/1", json, plot_path;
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
  p.Option("planner", "action (mobileAgentsAction, Alg. 3.7) or local (localSearch, Alg. 3.8)",
           &planner);
  p.Choices("planner", {"action", "local"});
  p.Option("depths", "search depths t_search, comma-separated (required)", &depths);
  p.Option("costs", "'seed' = (1,t_m),(t_m,1),(t_m^2,1), or BETA:GAMMA,...", &costs);
  p.Option("runs", "missions per point", &runs);
  p.Option("jobs", "threads", &jobs);
  p.Option("seed", "master seed; run r uses DeriveSeed(seed, r)", &seed);
  p.Option("out", "output directory (runs.csv, summary.csv, capture_index.png)", &out_dir);
  p.Option("shard", "K/N: run only the jobs with index % N == K-1", &shard);
  p.Option("json", "write the summary as JSON", &json);
  p.Option("plot", "plot file (.png or .svg) instead of DIR/capture_index.png", &plot_path);
  p.Switch("quiet", "no progress line", &quiet);
  p.Parse(args);
  if (depths.empty())
    throw cli::UsageError("--depths: expected a comma-separated list of search depths > 0");
  for (double d : depths) {
    if (!(d > 0)) throw cli::UsageError("--depths: every depth must be > 0, got " + ExactNum(d));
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
  EnsureDir(out_dir);
  auto sc = convert::LoadPursuitScenario(scenario);
  sim::SweepSpec spec;
  spec.problem = sc.problem;
  spec.planner = ParsePlanner(planner);
  spec.depths = depths;
  spec.costs = ParseCosts(costs, sc.problem.mission_time);
  spec.runs = runs;
  spec.seed = seed;
  spec.shard_index = shard_k - 1;
  spec.shard_count = shard_n;
  spec.planner_work_limit = sc.planner_work_limit;
  spec.planner_seconds = sc.planner_time_limit;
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
  std::vector<CsvRow> csv;
  for (const auto& r : rows) csv.push_back({Stem(scenario), planner, r});
  const auto points = WriteOutputs(out_dir, csv, plot_path);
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
