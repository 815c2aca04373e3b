// `vigil marsupial SCENARIO`: optimal carrier and passenger paths (seed §5.2), with the necessary
// conditions of §5.2.3 checked on the answer and a degeneracy verdict.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/common/stop_condition.h"
#include "core/marsupial/marsupial_solver.h"
#include "services/convert/marsupial_convert.h"
#include "services/os/scoped_interrupt.h"
#include "tools/common/cli.h"
#include "tools/common/output.h"
#include "tools/common/plot.h"
#include "tools/common/progress.h"
#include "tools/vigil/command.h"

namespace vigil::cmd {
namespace {

using namespace vigil::marsupial;

nlohmann::json PointJson(const Point2& p) { return {{"x", p.x()}, {"y", p.y()}}; }

std::string Pt(const Point2& p) {
  char b[96];
  std::snprintf(b, sizeof b, "(%.6g, %.6g), r = %.6g", p.x(), p.y(), p.norm());
  return b;
}

std::string ReleaseText(const MarsupialResult& r) {
  char b[160];
  if (!r.released) return "never released (stays on the carrier)";
  if (r.released_at_once) return "released at once (alpha = 0)";
  std::snprintf(b, sizeof b, "released at alpha = %.6g at %s", r.trajectory.alpha,
                Pt(r.trajectory.ReleasePoint()).c_str());
  return b;
}

void Plot(const std::string& path, const MarsupialProblem& p, const MarsupialResult& r) {
  plot::Figure fig;
  plot::Panel panel;
  char title[256];
  std::snprintf(title, sizeof title, "%s: passenger %s\nt_f = %.4g, J = %.6g%s",
                p.name.empty() ? "marsupial" : p.name.c_str(), ReleaseText(r).c_str(),
                r.trajectory.final_time, r.cost,
                r.degeneracy == Degeneracy::kNone ? "" : "   DEGENERATE: the path is not unique");
  panel.title = title;
  panel.xlabel = "x";
  panel.ylabel = "y";
  panel.equal_axes = true;
  const Trajectory& t = r.trajectory;
  plot::Series carrier{"carrier", plot::Style::kLines}, passenger{"passenger", plot::Style::kLines};
  carrier.color = "#1f77b4";
  passenger.color = "#d62728";
  carrier.width = passenger.width = 2.5;
  for (const auto& q : t.carrier.nodes) carrier.x.push_back(q.x()), carrier.y.push_back(q.y());
  if (r.released)
    for (const auto& q : t.passenger.nodes)
      passenger.x.push_back(q.x()), passenger.y.push_back(q.y());
  // Arrows at the end of the mission: position and direction (as in Figs 5.1-5.3).
  const double len = 0.06 * std::max(p.carrier_start.norm(), 1e-9);
  plot::Series arrows{"", plot::Style::kVectors};
  arrows.color = "black";
  auto arrow = [&](const Chain& c) {
    if (c.headings.empty()) return;
    const double u = c.headings.back();
    const Point2 e = c.nodes.back();
    arrows.x.push_back(e.x() - len * std::cos(u));
    arrows.y.push_back(e.y() - len * std::sin(u));
    arrows.dx.push_back(len * std::cos(u));
    arrows.dy.push_back(len * std::sin(u));
  };
  arrow(t.carrier);
  if (r.released) arrow(t.passenger);
  plot::Series start{"carrier start", plot::Style::kPoints},
      release{"release", plot::Style::kPoints}, object{"object and sensor", plot::Style::kPoints};
  start.x = {p.carrier_start.x()}, start.y = {p.carrier_start.y()};
  start.color = "#1f77b4", start.point_type = 5;
  object.x = {0.0}, object.y = {0.0};
  object.color = "black", object.point_type = 3, object.point_size = 2.0;
  release.color = "#2ca02c", release.point_type = 9, release.point_size = 1.8;
  if (r.released) release.x = {t.ReleasePoint().x()}, release.y = {t.ReleasePoint().y()};
  // The line through the object and x_c0, on which Theorem 5.2.3 puts both paths.
  plot::Series line{"line through object and start", plot::Style::kLines};
  line.color = "gray";
  line.dashed = true;
  line.width = 1.0;
  const Point2 far = 1.2 * p.carrier_start;
  line.x = {0.0, far.x()}, line.y = {0.0, far.y()};
  panel.series = {line, carrier, passenger, arrows, start, release, object};
  // A square window around both paths and the object, so equal axes do not squeeze the map.
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  for (const auto* s : {&carrier, &passenger}) {
    for (std::size_t i = 0; i < s->x.size(); ++i) {
      x0 = std::min(x0, s->x[i]), x1 = std::max(x1, s->x[i]);
      y0 = std::min(y0, s->y[i]), y1 = std::max(y1, s->y[i]);
    }
  }
  const double half = 0.55 * std::max(x1 - x0, y1 - y0), cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
  panel.xmin = cx - half, panel.xmax = cx + half, panel.ymin = cy - half, panel.ymax = cy + half;
  panel.legend = "outside right top";
  fig.AddPanel(panel);
  fig.SetPanelSize(1050, 800);
  fig.Save(path);
}

int Run(const std::vector<std::string>& args) {
  cli::ArgParser ap("vigil marsupial",
                    "optimal paths of a carrier and a passenger it may release (seed Chapter 5)");
  std::string scenario, plot_path, json_path, global = "scenario";
  int starts = 0, grid = 0;
  std::uint64_t seed = 0;
  double time_limit = 0.0;
  bool quiet = false;
  ap.Positional("SCENARIO", "marsupial scenario file (JSON, idl/proto/marsupial.proto)", &scenario);
  ap.Option("starts", "seeded SLSQP starts (0 = the scenario's, default 32)", &starts);
  ap.Option("grid", "heading segments per phase (0 = the scenario's, default 16)", &grid);
  ap.Option("seed", "master seed of the starts (0 = the scenario's, default 1)", &seed);
  ap.Option("global", "global stage: scenario, none or isres", &global);
  ap.Choices("global", {"scenario", "none", "isres"});
  ap.Option("time-limit", "wall-clock budget in seconds (0 = none)", &time_limit);
  ap.Option("plot", "plot both paths, the release point and the object (.png or .svg)", &plot_path);
  ap.Option("json", "write the result as JSON", &json_path);
  ap.Switch("quiet", "no progress on stderr", &quiet);
  ap.Parse(args);
  if (starts < 0) throw cli::UsageError("--starts: expected an integer >= 0");
  if (grid < 0) throw cli::UsageError("--grid: expected an integer >= 0");
  if (time_limit < 0 || !std::isfinite(time_limit))
    throw cli::UsageError("--time-limit: expected a number >= 0");

  convert::MarsupialInput in = convert::LoadMarsupialScenario(scenario);
  SolverOptions& o = in.options;
  if (starts > 0) o.starts = starts;
  if (grid > 0) o.grid = grid;
  if (seed > 0) o.seed = seed;
  if (global == "none") o.global = GlobalStage::kNone;
  if (global == "isres") o.global = GlobalStage::kIsres;
  if (auto e = o.Validate())
    throw cli::UsageError("--" + e->field.substr(7) + ": expected " + e->expected);
  const MarsupialProblem& p = in.problem;

  Progress progress("marsupial starts", static_cast<std::uint64_t>(o.starts), quiet);
  const ScopedInterrupt ctrl_c;  // Ctrl-C: report the best start so far, exit 130
  const StopCondition stop = StopCondition::AnyOf(
      {time_limit > 0 ? StopCondition::AfterSeconds(time_limit) : StopCondition(), ctrl_c.stop()});
  const MarsupialResult r = Solve(p, o, stop, [&](const SolveProgress&) { progress.Add(); });
  progress.Finish();

  const double rho_c = p.CostPerInformation(p.carrier), rho_p = p.CostPerInformation(p.passenger);
  std::printf("scenario %s (%s): %d starts, grid %d, seed %llu, global %s\n", p.name.c_str(),
              scenario.c_str(), o.starts, o.grid, static_cast<unsigned long long>(o.seed),
              o.global == GlobalStage::kIsres ? "isres" : "none");
  std::printf("status: %s: %s\n", std::string(SolveStatusName(r.status)).c_str(),
              r.message.c_str());
  nlohmann::json doc;
  doc["scenario"] = scenario;
  doc["name"] = p.name;
  doc["status"] = std::string(SolveStatusName(r.status));
  doc["message"] = r.message;
  doc["solver"] = {
      {"starts", o.starts},
      {"grid", o.grid},
      {"seed", o.seed},
      {"global", o.global == GlobalStage::kIsres ? "isres" : "none"},
      {"wall_seconds", r.stats.wall_seconds},
      {"evaluations", r.stats.nodes_expanded},
      {"feasible_starts", r.feasible_starts},
      {"agreeing_starts", r.agreeing_starts},
      {"global_stage_cost", std::isfinite(r.global_stage_cost) ? nlohmann::json(r.global_stage_cost)
                                                               : nlohmann::json(nullptr)}};
  doc["rho_carrier"] = rho_c;
  doc["rho_passenger"] = rho_p;
  // A stopped solve still reports its best point (flagged by status).
  const bool answer = !r.x.empty();
  bool success = r.HasAnswer();
  if (answer) {
    const Trajectory& t = r.trajectory;
    const double ic = p.reflectivity * p.carrier.sensor_quality * t.carrier.Integral();
    const double ip = p.reflectivity * p.passenger.sensor_quality * t.passenger.Integral();
    std::printf("passenger: %s\n", ReleaseText(r).c_str());
    std::printf("t_f = %.10g   cost J = %.12g   information I(t_f) = %.10g (I_f = %.10g)\n",
                t.final_time, r.cost, t.information, p.information);
    std::printf(
        "information gathered: carrier %.8g, passenger %.8g   (rho_c = %.6g, rho_p = %.6g;"
        " J = rho_c I_c + rho_p I_p)\n",
        ic, ip, rho_c, rho_p);
    std::printf("carrier final   %s\n", Pt(t.carrier.nodes.back()).c_str());
    std::printf("passenger final %s\n", Pt(t.passenger.nodes.back()).c_str());
    std::printf("necessary conditions (p_I (5.90) = %.10g, multiplier of I = I_f = %.10g):\n",
                r.conditions.p_info, r.conditions.p_info_nlp);
    nlohmann::json checks = nlohmann::json::array();
    for (const auto& c : r.conditions.checks) {
      std::printf("  %-28s %-26s residual %-11.3g tol %-8.1g %s  %s\n", c.name.c_str(),
                  c.equation.c_str(), c.residual, c.tolerance,
                  !c.applicable ? "n/a " : (c.Passed() ? "ok  " : "FAIL"), c.note.c_str());
      checks.push_back({{"name", c.name},
                        {"equation", c.equation},
                        {"residual", c.residual},
                        {"tolerance", c.tolerance},
                        {"applicable", c.applicable},
                        {"passed", c.Passed()},
                        {"note", c.note}});
    }
    if (!r.conditions.Passed())
      std::printf(
          "WARNING: the solution FAILS its necessary conditions: do not trust it as an optimum\n");
    std::printf("degeneracy: %s: %s\n", DegeneracyName(r.degeneracy).c_str(),
                r.degeneracy_note.c_str());
    success = success && r.conditions.Passed();
    doc["released"] = r.released;
    doc["released_at_once"] = r.released_at_once;
    doc["alpha"] = t.alpha;
    doc["beta"] = t.beta;
    doc["final_time"] = t.final_time;
    doc["cost"] = r.cost;
    doc["information"] = t.information;
    doc["information_carrier"] = ic;
    doc["information_passenger"] = ip;
    doc["constraint_violation"] = r.violation;
    doc["carrier_final"] = PointJson(t.carrier.nodes.back());
    doc["passenger_final"] = PointJson(t.passenger.nodes.back());
    doc["release_point"] = PointJson(t.ReleasePoint());
    doc["p_info"] = r.conditions.p_info;
    doc["p_info_nlp"] = r.conditions.p_info_nlp;
    doc["conditions_passed"] = r.conditions.Passed();
    doc["checks"] = checks;
    doc["degeneracy"] = DegeneracyName(r.degeneracy);
    doc["degeneracy_note"] = r.degeneracy_note;
    nlohmann::json cpath = nlohmann::json::array(), ppath = nlohmann::json::array();
    for (std::size_t i = 0; i < t.carrier.nodes.size(); ++i)
      cpath.push_back({{"t", t.carrier.times[i]},
                       {"x", t.carrier.nodes[i].x()},
                       {"y", t.carrier.nodes[i].y()}});
    for (std::size_t i = 0; i < t.passenger.nodes.size(); ++i)
      ppath.push_back({{"t", t.passenger.times[i]},
                       {"x", t.passenger.nodes[i].x()},
                       {"y", t.passenger.nodes[i].y()}});
    doc["carrier_path"] = cpath;
    doc["passenger_path"] = ppath;
  }
  std::printf("solver: %.3f s, %llu evaluations\n", r.stats.wall_seconds,
              static_cast<unsigned long long>(r.stats.nodes_expanded));
  doc["success"] = success;
  if (!json_path.empty()) out::WriteJson(json_path, doc);
  if (!plot_path.empty() && answer) Plot(plot_path, p, r);
  if (ctrl_c.interrupted()) return kInterruptedExit;
  return r.status == SolveStatus::kInvalid ? 2
                                           : (answer || r.status == SolveStatus::kStopped ? 0 : 1);
}

VIGIL_COMMAND("marsupial", "optimal carrier/passenger paths with release (seed Chapter 5)", &Run);

}  // namespace
}  // namespace vigil::cmd
