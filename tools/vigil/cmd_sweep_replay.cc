// `vigil sweep replay`: one run of a sweep alone, by the seed printed in runs.csv, with its metrics
// (and with --trace every decision and intruder event).
#include <cstdio>

#include "services/convert/pursuit_convert.h"
#include "sim/pursuit/pursuit_sweep.h"
#include "tools/common/cli.h"
#include "tools/common/output.h"
#include "tools/vigil/cmd_sweep.h"

namespace vigil::cmd::sweep {

int Replay(const std::vector<std::string>& args) {
  std::string scenario, planner = "action", json;
  double depth = 0, beta = 0, gamma = 0;
  std::uint64_t seed = 1;
  bool trace = false;
  cli::ArgParser p("vigil sweep replay",
                   "replays one run of a sweep (seed from runs.csv) and prints its metrics");
  p.Positional("SCENARIO", "pursuit scenario file (JSON)", &scenario);
  AddPlannerOption(p, &planner);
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

}  // namespace vigil::cmd::sweep
