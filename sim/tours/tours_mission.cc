#include "sim/tours/tours_mission.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/fuel/fuel_purchase.h"
#include "sim/visitation/visitation_mission.h"

namespace vigil::sim {

const ToursConfig& ToursConfig::Of(const MissionSpec& spec) {
  static const ToursConfig defaults;
  const auto* c = spec.ConfigAs<ToursConfig>();
  return c != nullptr ? *c : defaults;
}

fuel::FuelProblem FuelProblemOf(const MissionSpec& spec) {
  fuel::FuelProblem p;
  for (const auto& s : spec.stationary) p.objects.push_back({s.id, s.name, s.position, s.deadline});
  for (const auto& d : spec.depots) p.depots.push_back({d.id, d.name, d.position, d.price});
  if (!spec.mobile.empty()) {
    const MobileSpec& m = spec.mobile.front();
    p.vehicle = {m.speed, m.fuel_capacity, m.consumption_rate, m.initial_fuel};
  }
  return p;
}

namespace {

fuel::FuelResult SolveOf(const MissionSpec& spec) {
  return fuel::Solve(FuelProblemOf(spec), ToursConfig::Of(spec).bounds);
}

}  // namespace

ScheduleRoute SolveScheduleRoute(const MissionSpec& spec, double margin_per_visit) {
  const fuel::FuelProblem problem = FuelProblemOf(spec);
  const fuel::FuelResult result = SolveOf(spec);
  const fuel::PricedSchedule* best = result.Best();
  if (best == nullptr)
    throw std::runtime_error(
        "the tours plan needs a periodic schedule and vigil tours finds none: " +
        (result.infeasible_reason.empty() ? result.message : result.infeasible_reason));
  ScheduleRoute r;
  r.period = best->duration;
  r.cost_rate = best->cost_rate;
  const std::size_t n = problem.n();
  for (const int loc : best->visits) {
    const auto u = static_cast<std::size_t>(loc);
    r.nodes.push_back(u < n ? static_cast<std::int32_t>(problem.objects[u].id)
                            : DepotNode(problem.depots[u - n].id));
  }
  r.fuel_target.assign(r.nodes.size(), 0.0);
  // Level after the j-th purchase (3.29): the arrival level g_j plus the amount bought. The
  // lock-step makes the agent wait at every stop (the rest of its arrival step; up to three
  // steps for a command at the end of a route), and waiting away from a depot burns fuel (3.40):
  // each depot adds that much for every stop until the next depot, so the tank never runs dry
  // where the schedule plans to arrive empty.
  const std::vector<double> arrival = fuel::ArrivalLevels(best->legs, best->plan);
  const std::size_t visits = best->visits.size(), m = best->legs.size();
  for (std::size_t j = 0; j < m; ++j) {
    const std::size_t at = best->legs.visit_index[j];
    const std::size_t next = best->legs.visit_index[(j + 1) % m];
    std::size_t stops = 3;
    for (std::size_t i = (at + 1) % visits; i != next; i = (i + 1) % visits) ++stops;
    const double level = arrival[j] + best->plan.amount[j] + margin_per_visit * stops;
    r.fuel_target[at] = std::min(level, problem.vehicle.capacity);
  }
  return r;
}

ScheduleCoordinator::ScheduleCoordinator(const MissionSpec& spec)
    : route_(SolveScheduleRoute(
          spec,
          spec.mobile.empty() ? 0.0 : spec.runtime.step * spec.mobile.front().consumption_rate)) {}

std::vector<AgentCommand> ScheduleCoordinator::Decide(const Knowledge& k,
                                                      const std::vector<std::uint32_t>& deciding) {
  std::vector<AgentCommand> commands;
  const std::size_t L = route_.nodes.size();
  for (const std::uint32_t id : deciding) {
    const auto it = k.agents.find(id);
    if (it == k.agents.end()) continue;
    const auto where = std::find(route_.nodes.begin(), route_.nodes.end(), it->second.at);
    // At visit i: the next period starts at visit i + 1. Elsewhere: at visit 0.
    const std::size_t first =
        where == route_.nodes.end()
            ? 0
            : (static_cast<std::size_t>(where - route_.nodes.begin()) + 1) % L;
    AgentCommand c{id, route_.nodes[first], 0, route_.fuel_target[first], {}};
    const std::size_t legs = where == route_.nodes.end() ? L + 1 : L;
    for (std::size_t step = 1; step < legs; ++step) {
      const std::size_t i = (first + step) % L;
      c.then.push_back({route_.nodes[i], route_.fuel_target[i]});
    }
    commands.push_back(std::move(c));
  }
  return commands;
}

std::unique_ptr<Coordinator> ToursMission::MakeCoordinator(const MissionSpec& spec) const {
  if (ToursConfig::Of(spec).plan == "tours") return std::make_unique<ScheduleCoordinator>(spec);
  return std::make_unique<VisitationCoordinator>(spec);
}

Validation ToursMission::Validate(const MissionSpec& spec) const {
  const ToursConfig& c = ToursConfig::Of(spec);
  if (auto e = VisitationMission::Validate(spec)) return e;  // heuristic and reserve
  if (c.plan != "online" && c.plan != "tours")
    return FieldError{"runtime.plan", "\"online\" or \"tours\"", "\"" + c.plan + "\""};
  if (spec.depots.empty())
    return FieldError{"depots", "at least one priced depot (is_base false) for the tours mission",
                      "none"};
  for (std::size_t i = 0; i < spec.mobile.size(); ++i)
    if (spec.mobile[i].fuel_capacity <= 0)
      return FieldError{FieldPath("mobile", i, "fuel_capacity"),
                        "a number > 0 (the tours mission buys fuel)",
                        PrintNumber(spec.mobile[i].fuel_capacity)};
  if (c.plan != "tours") return std::nullopt;
  if (spec.mobile.size() != 1)
    return FieldError{"mobile", "exactly one mobile agent for runtime.plan \"tours\" (§3.2)",
                      std::to_string(spec.mobile.size())};
  if (spec.has_base)
    return FieldError{"depots",
                      "no base (is_base) for runtime.plan \"tours\": §3.2 prices every depot",
                      "a base"};
  if (auto e = FuelProblemOf(spec).Validate()) return e;
  if (auto e = c.bounds.Validate()) return e;
  const fuel::FuelResult r = SolveOf(spec);
  if (r.Best() == nullptr)
    return FieldError{"runtime.plan",
                      "a scenario with a periodic schedule (vigil tours finds none)",
                      r.infeasible_reason.empty() ? r.message : r.infeasible_reason};
  return std::nullopt;
}

}  // namespace vigil::sim
