// `vigil visit`: persistent visitation of stationary objects by one agent (seed §3.1).
// Runs a heuristic (EDF, k-step max-min / max-sum) or the exact feasibility search on a scenario,
// prints the outcome, and writes the slack-time trace (CSV), a plot like Figs. 3.1-3.4 and JSON.
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include "core/visitation/visitation_solver.h"
#include "services/convert/visitation_convert.h"
#include "services/os/scoped_interrupt.h"
#include "tools/common/cli.h"
#include "tools/common/number_format.h"
#include "tools/common/output.h"
#include "tools/common/plot.h"
#include "tools/common/progress.h"
#include "tools/vigil/command.h"

namespace vigil::cmd {
namespace {

using visitation::VisitationProblem;
using visitation::VisitationResult;

struct Options {
  std::string scenario, heuristic, csv, plot, json;
  double horizon = 0, time_limit = 0;
  bool exact = false, quiet = false;
};

std::uint32_t Id(const VisitationProblem& p, int index) {
  return p.objects[static_cast<std::size_t>(index)].id;
}

std::string Ids(const VisitationProblem& p, const std::vector<int>& seq) {
  std::ostringstream s;
  for (std::size_t i = 0; i < seq.size(); ++i) s << (i ? " " : "") << Id(p, seq[i]);
  return s.str();
}

/// Slack of every object at time `t` during the step after state k (x after step k, minus t - tau).
Eigen::VectorXd SlackAt(const VisitationResult& r, double t) {
  const Eigen::VectorXd& x = r.steps.empty() ? r.initial_slack : r.steps.back().slack;
  return x.array() - (t - r.EndTime());
}

std::string TraceCsv(const VisitationProblem& p, const VisitationResult& r) {
  const double unit = p.MinDeadline();
  std::ostringstream s;
  s.precision(10);
  s << "step,time,time_scaled,event,object,arrival_slack";
  for (const auto& o : p.objects) s << ",slack_" << o.id;
  s << "\n";
  auto row = [&](int step, double t, const char* event, int object, double arrival,
                 const Eigen::VectorXd& x) {
    s << step << ',' << t << ',' << t / unit << ',' << event << ',' << Id(p, object) << ',';
    if (std::isfinite(arrival)) s << arrival;
    for (Eigen::Index j = 0; j < x.size(); ++j) s << ',' << x(j);
    s << "\n";
  };
  row(0, 0.0, "start", r.start, NAN, r.initial_slack);
  for (const auto& st : r.steps)
    row(st.step, st.arrive, "visit", st.to, st.arrival_slack, st.slack);
  if (r.failure) {
    row(r.failure->step, r.failure->time, "overdue", r.failure->object, NAN,
        SlackAt(r, r.failure->time));
  }
  return s.str();
}

std::string Outcome(const VisitationResult& r) {
  if (r.status == SolveStatus::kOptimal) return "feasible";
  if (r.status == SolveStatus::kInfeasible) return "infeasible";
  if (r.failure) return "failure";
  if (r.status == SolveStatus::kStopped) return "stopped";
  return r.HasAnswer() ? "success" : "failure";
}

void SavePlot(const std::string& path, const std::string& name, const VisitationProblem& p,
              const VisitationResult& r, const std::string& headline) {
  static const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                                  "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f"};
  const double unit = p.MinDeadline();
  plot::Figure fig;
  plot::Panel& panel = fig.AddPanel();
  panel.title = name + ": " + headline;
  panel.xlabel = "dimensionless time t / min r_i   (min r_i = " + Num(unit, 5) + " time units)";
  panel.ylabel = "slack x_i / min r_i";
  const int n = p.size();
  std::vector<plot::Series> lines(static_cast<std::size_t>(n)), marks(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) {
    auto& l = lines[static_cast<std::size_t>(j)];
    const auto& o = p.objects[static_cast<std::size_t>(j)];
    l.title = o.name.empty() ? "object " + std::to_string(o.id) : o.name;
    l.color = kColors[j % 10];
    l.x.push_back(0.0);
    l.y.push_back(r.initial_slack(j) / unit);
    auto& m = marks[static_cast<std::size_t>(j)];
    m.style = plot::Style::kPoints;
    m.color = l.color;
    m.point_size = 0.9;
  }
  for (const auto& st : r.steps) {
    for (int j = 0; j < n; ++j) {
      auto& l = lines[static_cast<std::size_t>(j)];
      l.x.push_back(st.arrive / unit);
      l.y.push_back((j == st.to ? st.arrival_slack : st.slack(j)) / unit);
      if (j == st.to) {  // the reset: a vertical jump, marked as a visit
        l.x.push_back(st.arrive / unit);
        l.y.push_back(st.slack(j) / unit);
        marks[static_cast<std::size_t>(j)].x.push_back(st.arrive / unit);
        marks[static_cast<std::size_t>(j)].y.push_back(st.slack(j) / unit);
      }
    }
  }
  double ymax = r.initial_slack.maxCoeff() / unit;
  if (r.failure) {
    const Eigen::VectorXd x = SlackAt(r, r.failure->time);
    for (int j = 0; j < n; ++j) {
      lines[static_cast<std::size_t>(j)].x.push_back(r.failure->time / unit);
      lines[static_cast<std::size_t>(j)].y.push_back(x(j) / unit);
    }
  }
  for (auto& l : lines) panel.series.push_back(std::move(l));
  for (auto& m : marks) panel.series.push_back(std::move(m));
  const double t_end = (r.failure ? r.failure->time : r.EndTime()) / unit;
  plot::Series zero{"", plot::Style::kLines, {0.0, t_end}, {0.0, 0.0}};
  zero.color = "#555555";
  zero.width = 1.0;
  zero.dashed = true;
  panel.series.push_back(zero);
  if (r.regime && r.status != SolveStatus::kOptimal) {
    const double t = r.regime->transient_time / unit;
    plot::Series start{"periodic from here", plot::Style::kLines, {t, t}, {0.0, ymax}};
    start.color = "#000000";
    start.width = 1.0;
    start.dashed = true;
    panel.series.push_back(start);
  }
  if (r.failure) {
    plot::Series miss{"missed deadline", plot::Style::kPoints, {r.failure->time / unit}, {0.0}};
    miss.color = "#000000";
    miss.point_type = 2;
    miss.point_size = 3.0;
    panel.series.push_back(miss);
  }
  panel.ymin = std::min(0.0, -0.02 * ymax);
  panel.ymax = 1.08 * ymax;
  panel.xmin = 0.0;
  panel.xmax = std::max(t_end, 1e-9);
  fig.SetPanelSize(1200, 560);
  fig.Save(path);
}

int RunVisit(const std::vector<std::string>& args) {
  Options o;
  cli::ArgParser parser("vigil visit",
                        "persistent visitation (seed §3.1): run a heuristic or the exact search");
  parser.Positional("SCENARIO", "scenario file (JSON; objects = stationary[], agent = mobile[0])",
                    &o.scenario);
  parser.Option("heuristic",
                "edf, mm1, ms1, mm2, ms2, ..., mmK, msK (default: the scenario's, else mm2)",
                &o.heuristic);
  parser.Option("horizon",
                "time to simulate (default: the scenario's, else automatic: until three periods of "
                "the periodic regime are shown, at most 20 x the largest deadline)",
                &o.horizon);
  parser.Switch("exact", "decide feasibility exactly; trace and plot replay the cycle found",
                &o.exact);
  parser.Option("time-limit", "seconds the exact search may take (0 = the scenario's, else none)",
                &o.time_limit);
  parser.Option("csv", "write the slack-time trace here", &o.csv);
  parser.Option("plot", "write the slack plot here (.png or .svg)", &o.plot);
  parser.Option("json", "write the outcome here (top-level `success`)", &o.json);
  parser.Switch("quiet", "print nothing (exit code and files only)", &o.quiet);
  parser.Parse(args);
  convert::VisitationScenario sc = convert::LoadVisitationScenario(o.scenario);
  if (parser.Given("heuristic")) {
    auto h = visitation::ParseHeuristic(o.heuristic);
    if (!h) {
      throw cli::UsageError("--heuristic: expected edf, mmK or msK with K = 1.." +
                            std::to_string(visitation::kMaxDepth) + ", got '" + o.heuristic + "'");
    }
    sc.heuristic = *h;
  }
  if (parser.Given("horizon")) {
    if (!(o.horizon > 0)) throw cli::UsageError("--horizon: expected a time > 0");
    sc.horizon = o.horizon;
  }
  if (parser.Given("time-limit")) {
    if (o.time_limit < 0) throw cli::UsageError("--time-limit: expected seconds >= 0");
    sc.exact_time_limit = o.time_limit;
  }
  const VisitationProblem& p = sc.problem;
  visitation::SimulationOptions sim;
  sim.horizon = sc.horizon;

  VisitationResult result, exact;
  bool interrupted = false;
  {
    const ScopedInterrupt ctrl_c;
    const StopCondition interrupt = ctrl_c.stop();
    if (o.exact) {
      const StopCondition stop =
          sc.exact_time_limit > 0
              ? StopCondition::AnyOf({StopCondition::AfterSeconds(sc.exact_time_limit), interrupt})
              : interrupt;
      // Shown only once the search is long (the first callback comes after 4096 states).
      std::unique_ptr<Progress> progress;
      exact = visitation::Solve(p, {.method = visitation::VisitationMethod::kExact}, stop,
                                [&](const SolveProgress& states) {
                                  if (!progress) {
                                    progress = std::make_unique<Progress>("exact search: states", 0,
                                                                          o.quiet);
                                  }
                                  progress->Add(states.done - progress->done());
                                });
      if (progress) progress->Finish();
      if (exact.status == SolveStatus::kOptimal) {
        result = visitation::ReplayCycle(p, exact.regime->cycle, sim, interrupt);
      } else {
        result = exact;
      }
      result.solver = "exact";
    } else {
      result = visitation::Solve(p, {.heuristic = sc.heuristic, .simulation = sim}, interrupt);
    }
    interrupted = ctrl_c.interrupted();
  }
  if (interrupted) std::fprintf(stderr, "vigil visit: interrupted; reporting the run so far\n");
  const bool success = o.exact ? exact.status == SolveStatus::kOptimal : result.HasAnswer();
  const VisitationResult& head = o.exact ? exact : result;
  const double unit = p.MinDeadline();
  const double horizon = result.horizon > 0 ? result.horizon : visitation::ResolveHorizon(p, sim);
  const Eigen::VectorXd rates = result.VisitRates(p.size());

  std::string headline;
  if (o.exact) {
    headline = "exact search: " + Outcome(exact);
    if (exact.regime)
      headline += ", cycle of " + std::to_string(exact.regime->period_steps) + " visits";
  } else {
    headline = result.solver + ": " + Outcome(result);
    if (result.failure) {
      headline += " at step " + std::to_string(result.failure->step);
    } else if (result.regime) {
      headline += ", periodic (" + std::to_string(result.regime->period_steps) + " steps)";
    }
  }

  if (!o.quiet) {
    std::printf("%s: %d objects, speed %s, start object %u, %s, horizon %s (%s x min deadline)\n",
                sc.name.c_str(), p.size(), Num(p.speed).c_str(), Id(p, p.StartIndex()),
                o.exact ? "exact search" : ("heuristic " + result.solver).c_str(),
                Num(horizon).c_str(), Num(horizon / unit, 4).c_str());
    std::printf("outcome: %s - %s\n", success ? "SUCCESS" : "FAILURE", head.message.c_str());
    if (!o.exact && result.failure) {
      std::printf("failure: step %d, time %s (%s x min deadline), object %u misses its deadline\n",
                  result.failure->step, Num(result.failure->time).c_str(),
                  Num(result.failure->time / unit, 4).c_str(), Id(p, result.failure->object));
    }
    if (head.regime) {
      const auto& reg = *head.regime;
      if (!o.exact) {
        std::printf("transient: %d steps, time %s\n", reg.transient_steps,
                    Num(reg.transient_time).c_str());
      }
      std::printf("period: %d steps, time %s (%s x min deadline)\ncycle: %s\n", reg.period_steps,
                  Num(reg.period_time).c_str(), Num(reg.period_time / unit, 4).c_str(),
                  Ids(p, reg.cycle).c_str());
    }
    if (std::isfinite(head.margin)) {
      std::printf("margin: %s (%s)\n", Num(head.margin).c_str(),
                  head.failure  ? "the slack the failing step would end with"
                  : head.regime ? "least slack on arrival in the cycle"
                                : "least slack on arrival over the run");
    }
    if (success || !result.steps.empty()) {
      std::printf("visit rates (visits per time unit%s):",
                  result.regime ? ", periodic regime" : ", whole run");
      for (int j = 0; j < p.size(); ++j)
        std::printf("  %u: %s", Id(p, j), Num(rates(j), 4).c_str());
      std::printf("\n");
    }
    std::printf("steps: %zu to time %s; search: %llu nodes, %llu pruned, %.3f s\n",
                result.steps.size(), Num(result.EndTime()).c_str(),
                static_cast<unsigned long long>(head.stats.nodes_expanded),
                static_cast<unsigned long long>(head.stats.nodes_pruned), head.stats.wall_seconds);
  }

  if (!o.csv.empty()) out::WriteText(o.csv, TraceCsv(p, result));
  if (!o.plot.empty()) SavePlot(o.plot, sc.name, p, result, headline);
  if (!o.json.empty()) {
    nlohmann::json j;
    j["success"] = success;
    j["scenario"] = sc.name;
    j["solver"] = o.exact ? "exact" : result.solver;
    j["status"] = std::string(SolveStatusName(head.status));
    j["message"] = head.message;
    j["proven_forever"] = head.regime.has_value() && success;
    j["horizon"] = horizon;
    j["time_unit"] = unit;
    j["steps"] = result.steps.size();
    j["end_time"] = result.EndTime();
    j["failure_step"] = nullptr;
    j["failure_time"] = nullptr;
    j["failure_object"] = nullptr;
    if (!o.exact && result.failure) {
      j["failure_step"] = result.failure->step;
      j["failure_time"] = result.failure->time;
      j["failure_object"] = Id(p, result.failure->object);
    }
    j["period"] = nullptr;
    j["cycle"] = nlohmann::json::array();
    if (head.regime) {
      const auto& reg = *head.regime;
      j["period"] = {{"steps", reg.period_steps},
                     {"time", reg.period_time},
                     {"transient_steps", reg.transient_steps},
                     {"transient_time", reg.transient_time}};
      for (int c : reg.cycle) j["cycle"].push_back(Id(p, c));
    }
    j["margin"] =
        std::isfinite(head.margin) ? nlohmann::json(head.margin) : nlohmann::json(nullptr);
    j["visit_rates"] = nlohmann::json::object();
    for (int k = 0; k < p.size(); ++k) j["visit_rates"][std::to_string(Id(p, k))] = rates(k);
    j["stats"] = {{"nodes_expanded", head.stats.nodes_expanded},
                  {"nodes_pruned", head.stats.nodes_pruned},
                  {"wall_seconds", head.stats.wall_seconds}};
    out::WriteJson(o.json, j);
  }
  return interrupted ? kInterruptedExit : 0;
}

VIGIL_COMMAND("visit", "persistent visitation (seed §3.1): heuristics, exact search, slack plots",
              &RunVisit);

}  // namespace
}  // namespace vigil::cmd
