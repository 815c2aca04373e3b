// `vigil sweep bench`: planner time per decision against search depth (median, p95 over the
// decisions of `runs` missions, sim::Quantile) for both planners, and the deepest exhaustive
// search within a time budget.
#include <cstdio>

#include "services/convert/pursuit_convert.h"
#include "sim/monte_carlo.h"
#include "sim/pursuit/pursuit_sweep.h"
#include "tools/common/cli.h"
#include "tools/common/output.h"
#include "tools/vigil/cmd_sweep.h"

namespace vigil::cmd::sweep {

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

}  // namespace vigil::cmd::sweep
