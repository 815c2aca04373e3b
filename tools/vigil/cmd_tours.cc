// `vigil tours`: the minimum cost-rate path of seed §3.2 (persistent visitation with fuel and
// refuelling depots): tour search, periodic fuel purchases, replay, report, map and timeline.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>

#include "core/fuel/tour_search.h"
#include "services/convert/fuel_convert.h"
#include "services/os/scoped_interrupt.h"
#include "tools/common/cli.h"
#include "tools/common/number_format.h"
#include "tools/common/output.h"
#include "tools/common/plot.h"
#include "tools/common/progress.h"
#include "tools/vigil/command.h"

namespace vigil::cmd {
namespace {

using fuel::FuelProblem;
using fuel::PricedSchedule;

/// Seconds a search may take when neither --time-budget nor fuel.time_budget says: long deadlines
/// allow astronomically many tours, and a command that never returns helps nobody.
constexpr double kDefaultTimeBudget = 60.0;

std::string Route(const FuelProblem& p, const std::vector<int>& visits) {
  std::string s;
  for (int v : visits) s += p.Label(v) + " -> ";
  return s + p.Label(visits.front());
}

nlohmann::json ScheduleJson(const FuelProblem& p, const PricedSchedule& s) {
  nlohmann::json j;
  j["route"] = Route(p, s.visits);
  for (int v : s.visits) {
    j["visits"].push_back({{"location", p.Label(v)}, {"field", p.FieldOf(v)}});
  }
  j["visits_per_period"] = s.visits.size();
  j["tour_time"] = s.duration;
  j["cost_per_period"] = s.plan.cost;
  j["cost_rate"] = s.cost_rate;
  j["purchases"] = nlohmann::json::array();
  std::map<int, double> per_depot;
  for (std::size_t k = 0; k < s.legs.size(); ++k) {
    const int loc = s.visits[s.legs.visit_index[k]];
    per_depot[loc] += s.plan.amount[k];
    j["purchases"].push_back({{"depot", p.Label(loc)},
                              {"field", p.FieldOf(loc)},
                              {"visit_index", s.legs.visit_index[k]},
                              {"price", s.legs.price[k]},
                              {"amount", s.plan.amount[k]}});
  }
  for (const auto& [loc, amount] : per_depot) {
    j["per_depot"].push_back(
        {{"depot", p.Label(loc)}, {"price", p.Price(loc)}, {"amount", amount}});
  }
  if (s.replay) {
    const auto& r = *s.replay;
    j["initial_fuel"] = r.initial_fuel;
    j["min_fuel"] = r.min_fuel;
    j["max_fuel"] = r.max_fuel;
    j["fuel_margin_to_empty"] = r.min_fuel;
    j["fuel_margin_to_full"] = p.vehicle.capacity - r.max_fuel;
    j["min_slack_margin"] = r.min_slack_margin;
    for (std::size_t i = 0; i < r.slack_margin.size(); ++i) {
      j["slack_margins"][p.Label(static_cast<int>(i))] = r.slack_margin[i];
    }
  }
  return j;
}

void PrintSchedule(const FuelProblem& p, const PricedSchedule& s) {
  std::cout << "  route: " << Route(p, s.visits) << "\n";
  std::cout << "  visits per period " << s.visits.size() << ", tour time " << Num(s.duration)
            << ", cost per period " << Num(s.plan.cost) << ", cost rate " << Num(s.cost_rate)
            << " per unit time\n";
  std::cout << "  purchases:";
  std::map<int, double> per_depot;
  for (std::size_t k = 0; k < s.legs.size(); ++k) {
    const int loc = s.visits[s.legs.visit_index[k]];
    per_depot[loc] += s.plan.amount[k];
    std::cout << " " << Num(s.plan.amount[k]) << " at " << p.Label(loc) << " (visit "
              << s.legs.visit_index[k] + 1 << ");";
  }
  std::cout << "\n  per depot:";
  for (const auto& [loc, amount] : per_depot) {
    std::cout << " " << p.Label(loc) << " (price " << Num(p.Price(loc)) << ") " << Num(amount)
              << ";";
  }
  std::cout << "\n";
  if (!s.replay) return;
  const auto& r = *s.replay;
  std::cout << "  initial fuel f0 = " << Num(r.initial_fuel) << " (scenario has "
            << Num(p.vehicle.initial_fuel) << "); fuel stays in [" << Num(r.min_fuel) << ", "
            << Num(r.max_fuel) << "] of [0, " << Num(p.vehicle.capacity) << "]\n";
  std::cout << "  slack margins (r_i - longest gap):";
  for (std::size_t i = 0; i < r.slack_margin.size(); ++i) {
    std::cout << " " << p.Label(static_cast<int>(i)) << " " << Num(r.slack_margin[i]) << ";";
  }
  std::cout << " min " << Num(r.min_slack_margin) << "\n";
}

std::string TimelinePath(const std::string& map_path) {
  const std::filesystem::path path(map_path);
  return (path.parent_path() / (path.stem().string() + "-timeline" + path.extension().string()))
      .string();
}

void Plot(const FuelProblem& p, const PricedSchedule* best, const std::string& path,
          const std::string& name) {
  plot::Figure map("fuel tours: " + name);
  plot::Panel& m = map.AddPanel({"objects, depots and the best schedule", "x", "y"});
  m.equal_axes = true;
  plot::Series objects{"stationary objects", plot::Style::kPoints};
  objects.color = "#1f77b4";
  objects.point_size = 1.6;
  plot::Series depots{"depots (price)", plot::Style::kPoints};
  depots.color = "#d62728";
  depots.point_type = 5;
  depots.point_size = 1.8;
  plot::Series labels{"", plot::Style::kLabels};
  for (int loc = 0; loc < static_cast<int>(p.LocationCount()); ++loc) {
    const Point2 x = p.Position(loc);
    auto& s = p.IsDepot(loc) ? depots : objects;
    s.x.push_back(x.x());
    s.y.push_back(x.y());
    labels.x.push_back(x.x());
    labels.y.push_back(x.y());
    labels.labels.push_back(p.IsDepot(loc) ? p.Label(loc) + " ($" + Num(p.Price(loc)) + ")"
                                           : p.Label(loc) + " (r=" + Num(p.Deadline(loc)) + ")");
  }
  if (best) {
    plot::Series route{"best schedule", plot::Style::kVectors};
    route.color = "#2ca02c";
    for (std::size_t k = 0; k < best->visits.size(); ++k) {
      const Point2 a = p.Position(best->visits[k]);
      const Point2 b = p.Position(best->visits[(k + 1) % best->visits.size()]);
      route.x.push_back(a.x());
      route.y.push_back(a.y());
      route.dx.push_back(b.x() - a.x());
      route.dy.push_back(b.y() - a.y());
    }
    m.series.push_back(route);
  }
  m.series.push_back(objects);
  m.series.push_back(depots);
  m.series.push_back(labels);
  map.SetPanelSize(900, 700);
  map.Save(path);
  if (!best || !best->replay) return;

  plot::Figure tl("mission state over two periods of " + Route(p, best->visits));
  plot::Panel sp{"slack times x_i(t) (3.9)", "time", "slack"};
  for (std::size_t i = 0; i < p.n(); ++i) {
    plot::Series s{p.Label(static_cast<int>(i)), plot::Style::kLines};
    for (const auto& sample : best->replay->samples) {
      s.x.push_back(sample.time);
      s.y.push_back(sample.slack[i]);
    }
    sp.series.push_back(s);
  }
  plot::Panel fp{"fuel f(t) (3.23)", "time", "fuel"};
  plot::Series f{"fuel", plot::Style::kLines};
  f.color = "#d62728";
  plot::Series cap{"capacity F", plot::Style::kLines};
  cap.dashed = true;
  cap.color = "#555555";
  for (const auto& sample : best->replay->samples) {
    f.x.push_back(sample.time);
    f.y.push_back(sample.fuel);
  }
  cap.x = {0.0, best->replay->samples.back().time};
  cap.y = {p.vehicle.capacity, p.vehicle.capacity};
  fp.series = {f, cap};
  sp.xmin = fp.xmin = 0.0;
  sp.xmax = fp.xmax = best->replay->samples.back().time;
  sp.ymin = 0.0;
  fp.ymin = 0.0;
  fp.ymax = p.vehicle.capacity * 1.1;
  tl.AddPanel(std::move(sp));
  tl.AddPanel(std::move(fp));
  tl.SetPanelSize(1000, 380);
  tl.Save(TimelinePath(path));
}

int RunTours(const std::vector<std::string>& args) {
  cli::ArgParser ap("vigil tours",
                    "minimum cost-rate persistent visitation path with fuel depots (seed §3.2)");
  std::string scenario_path, plot_path, json_path;
  std::uint64_t max_tours = 0;
  double budget = -1.0;
  int max_length = -1, top = 5;
  bool quiet = false, seed_pruning = false;
  ap.Positional("SCENARIO",
                "scenario JSON (stationary[], depots[] with price, mobile[0] with fuel)",
                &scenario_path);
  ap.Option("max-tours",
            "stop the tour search after N tours (0 = no limit; absent = scenario's fuel.max_tours)",
            &max_tours);
  ap.Option("time-budget",
            "seconds for the searches (0 = no limit; absent = scenario's fuel.time_budget, or " +
                Num(kDefaultTimeBudget) + " s when the scenario sets none)",
            &budget);
  ap.Option(
      "max-length",
      "general cyclic search: visits per period (0 = skip; negative = scenario's, default n+q+2)",
      &max_length);
  ap.Option("top", "how many of the best tours to list", &top);
  ap.Option("plot",
            "map of objects, depots and the best schedule (.png/.svg); the slack and fuel "
            "timeline goes to <stem>-timeline.<ext>",
            &plot_path);
  ap.Option("json", "write the result as JSON", &json_path);
  ap.Switch("seed-pruning", "prune with Algorithm 3.3 only (no look-ahead), for comparison",
            &seed_pruning);
  ap.Switch("quiet", "no progress on stderr", &quiet);
  ap.Parse(args);
  if (top < 0) throw cli::UsageError("--top: expected a count >= 0");
  auto sc = convert::LoadFuelScenario(scenario_path);
  FuelProblem& p = sc.problem;
  fuel::SearchBounds& bounds = sc.options;
  if (ap.Given("max-tours")) bounds.max_tours = max_tours;
  if (max_length >= 0) bounds.max_cycle_length = static_cast<std::size_t>(max_length);
  if (seed_pruning) bounds.lookahead = false;
  bounds.keep_tours = static_cast<std::size_t>(top);
  if (auto e = bounds.Validate()) throw cli::UsageError("--max-length: " + e->ToString());
  if (ap.Given("time-budget") && !(budget >= 0.0 && std::isfinite(budget)))
    throw cli::UsageError("--time-budget: expected seconds >= 0 (0 = no limit), got " +
                          Num(budget));
  // A tour may last up to the longest deadline, so long deadlines mean astronomically many
  // tours: without a budget of its own a search stops after kDefaultTimeBudget and says so.
  std::string budget_source = "--time-budget";
  if (!ap.Given("time-budget")) {
    budget = sc.time_budget > 0.0 ? sc.time_budget : kDefaultTimeBudget;
    budget_source = sc.time_budget > 0.0 ? "fuel.time_budget" : "default";
  }
  const ScopedInterrupt ctrl_c;  // Ctrl-C: report the best schedule so far, exit 130
  const StopCondition stop = StopCondition::AnyOf(
      {budget > 0.0 ? StopCondition::AfterSeconds(budget) : StopCondition(), ctrl_c.stop()});

  Progress progress("partial schedules explored", 0, quiet);
  const auto result = fuel::Solve(p, bounds, stop, [&](const SolveProgress& explored) {
    progress.Add(explored.done - progress.done());
  });
  progress.Add(result.tours.explored + result.cycles.explored - progress.done());
  progress.Finish();

  std::cout << "scenario: " << (sc.name.empty() ? scenario_path : sc.name) << " (" << p.n()
            << " objects, " << p.q() << " depots; F = " << Num(p.vehicle.capacity)
            << ", f_c = " << Num(p.vehicle.consumption_rate)
            << ", endurance r_f = " << Num(p.Endurance()) << ", v = " << Num(p.vehicle.speed)
            << ")\n";
  std::cout << "time budget: "
            << (budget > 0.0 ? Num(budget) + " s (" + budget_source + ")" : std::string("none"))
            << "\n";
  std::cout << "status: " << SolveStatusName(result.status) << ": " << result.message << "\n";
  std::cout << "tour search: " << result.tours.found << " tours found, " << result.tours.explored
            << " partial tours explored, " << result.tours.pruned << " extensions pruned"
            << (result.tours.cut ? " (cut)" : "") << ", " << Num(result.stats.wall_seconds)
            << " s in all\n";
  if (!result.infeasible_reason.empty())
    std::cout << "infeasible: " << result.infeasible_reason << "\n";
  if (result.best_tour) {
    std::cout << "best tour (minimum cost rate, 3.35):\n";
    PrintSchedule(p, *result.best_tour);
  }
  if (result.cycles.ran) {
    std::cout << "general cyclic search (at most " << bounds.max_cycle_length
              << " visits per period): " << result.cycles.found << " schedules, "
              << result.cycles.explored << " partial schedules explored"
              << (result.cycles.cut ? " (cut)" : "") << "\n";
    if (result.best_cycle && result.cycle_wins) {
      std::cout << "  a general schedule WINS: cost rate " << Num(result.best_cycle->cost_rate)
                << " < best tour's "
                << (result.best_tour ? Num(result.best_tour->cost_rate) : std::string("(none)"))
                << "\n";
      PrintSchedule(p, *result.best_cycle);
    } else if (result.best_cycle) {
      std::cout << "  best general schedule: cost rate " << Num(result.best_cycle->cost_rate)
                << " (no better than the best tour)\n";
    }
  }
  if (result.kept_tours.size() > 1) {
    std::cout << "best " << result.kept_tours.size() << " tours:\n";
    for (const auto& t : result.kept_tours) {
      std::cout << "  " << Num(t.cost_rate) << "  time " << Num(t.duration) << "  "
                << Route(p, t.visits) << "\n";
    }
  }

  const PricedSchedule* best = result.Best();
  if (!plot_path.empty()) {
    Plot(p, best, plot_path, sc.name.empty() ? scenario_path : sc.name);
    std::cout << "plot: " << plot_path;
    if (best) std::cout << " and " << TimelinePath(plot_path);
    std::cout << "\n";
  }
  if (!json_path.empty()) {
    nlohmann::json j;
    j["success"] = best != nullptr;
    j["status"] = SolveStatusName(result.status);
    j["message"] = result.message;
    j["scenario"] = sc.name;
    j["endurance"] = p.Endurance();
    for (const auto* pair : {&result.tours, &result.cycles}) {
      nlohmann::json c = {{"ran", pair->ran},
                          {"found", pair->found},
                          {"explored", pair->explored},
                          {"pruned", pair->pruned},
                          {"cut", pair->cut}};
      j[pair == &result.tours ? "tour_search" : "cyclic_search"] = c;
    }
    j["cyclic_search"]["max_length"] = bounds.max_cycle_length;
    j["wall_seconds"] = result.stats.wall_seconds;
    j["time_budget"] = budget;
    j["time_budget_source"] = budget > 0.0 ? budget_source : "none";
    j["infeasible_reason"] = result.infeasible_reason;
    j["cycle_wins"] = result.cycle_wins;
    if (best) j["best"] = ScheduleJson(p, *best);
    if (result.best_tour) j["best_tour"] = ScheduleJson(p, *result.best_tour);
    if (result.best_cycle) j["best_cycle"] = ScheduleJson(p, *result.best_cycle);
    j["top_tours"] = nlohmann::json::array();
    for (const auto& t : result.kept_tours) {
      j["top_tours"].push_back(
          {{"route", Route(p, t.visits)}, {"cost_rate", t.cost_rate}, {"tour_time", t.duration}});
    }
    out::WriteJson(json_path, j);
  }
  return ctrl_c.interrupted() ? kInterruptedExit : 0;
}

}  // namespace

VIGIL_COMMAND("tours", "minimum cost-rate visitation path with fuel and depots (seed §3.2)",
              &RunTours);

}  // namespace vigil::cmd
