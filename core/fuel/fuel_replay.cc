#include "core/fuel/fuel_replay.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace vigil::fuel {

namespace {

[[noreturn]] void Broken(const std::string& what) {
  throw std::logic_error("replay of a reported schedule broke a bound: " + what);
}

}  // namespace

Replay ReplaySchedule(const FuelProblem& problem, const std::vector<int>& visits,
                      const DepotLegs& legs, const PurchasePlan& plan, int periods) {
  if (visits.empty() || problem.IsDepot(visits.front())) Broken("a period must start at an object");
  if (!plan.feasible || plan.amount.size() != legs.size())
    Broken("the purchase plan is not feasible");
  periods = std::max(periods, 2);
  const Eigen::MatrixXd travel = problem.TravelTimes();
  const double cap = problem.vehicle.capacity, fc = problem.vehicle.consumption_rate;
  const double tol = 1e-7 * std::max(1.0, cap);
  const double ttol = 1e-9 * std::max(1.0, travel.maxCoeff() * static_cast<double>(visits.size()));
  const std::size_t n = problem.n(), len = visits.size();

  std::vector<double> bought(len, 0.0);  // purchase at schedule index k (3.19: 0 at objects)
  for (std::size_t j = 0; j < legs.size(); ++j) bought[legs.visit_index[j]] = plan.amount[j];

  Replay r;
  r.initial_fuel = plan.arrival_first + legs.burn_before_first;  // f_0 (3.35)
  r.slack_margin.assign(n, std::numeric_limits<double>::infinity());
  r.min_fuel = std::numeric_limits<double>::infinity();
  r.max_fuel = -std::numeric_limits<double>::infinity();

  // Initial conditions (3.20): every slack at its deadline, fuel f_0, at the first visit.
  MissionSample state;
  state.slack.resize(n);
  for (std::size_t i = 0; i < n; ++i) state.slack[i] = problem.objects[i].deadline;
  state.fuel = r.initial_fuel;
  if (state.fuel > cap + tol || state.fuel < -tol) Broken("f_0 outside [0, F]");
  r.samples.push_back(state);
  std::vector<bool> seen(n, false);
  seen[static_cast<std::size_t>(visits.front())] = true;
  std::vector<double> period_start_fuel;

  for (int p = 0; p < periods; ++p) {
    period_start_fuel.push_back(state.fuel);
    for (std::size_t k = 0; k < len; ++k) {
      const int from = visits[k], to = visits[(k + 1) % len];
      if (from == to) Broken("two consecutive visits to " + problem.Label(to) + " (3.22)");
      const double dt = travel(from, to);
      state.time += dt;
      for (auto& x : state.slack) x -= dt;  // (3.9) between visits
      state.fuel -= fc * dt;                // (3.23) between visits
      r.samples.push_back(state);
      r.min_fuel = std::min(r.min_fuel, state.fuel);
      if (state.fuel < -tol) {
        std::ostringstream s;
        s << "fuel " << state.fuel << " < 0 on arrival at " << problem.Label(to)
          << " (t = " << state.time << ")";
        Broken(s.str());
      }
      for (std::size_t i = 0; i < n; ++i) {
        if (state.slack[i] < -ttol) {
          std::ostringstream s;
          s << "slack of " << problem.Label(static_cast<int>(i)) << " is " << state.slack[i]
            << " < 0 at t = " << state.time;
          Broken(s.str());
        }
      }
      const std::size_t at = (k + 1) % len;
      if (problem.IsDepot(to)) {
        state.fuel += bought[at];
        r.max_fuel = std::max(r.max_fuel, state.fuel);
        if (state.fuel > cap + tol) {
          std::ostringstream s;
          s << "fuel " << state.fuel << " > capacity " << cap << " after buying at "
            << problem.Label(to);
          Broken(s.str());
        }
      } else {
        const auto i = static_cast<std::size_t>(to);
        if (p > 0) r.slack_margin[i] = std::min(r.slack_margin[i], state.slack[i]);
        state.slack[i] = problem.objects[i].deadline;  // reset on a visit (3.9)
        seen[i] = true;
      }
      r.samples.push_back(state);
    }
    if (p == 0) r.period = state.time;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!seen[i]) Broken(problem.Label(static_cast<int>(i)) + " is never visited");
  }
  if (std::abs(state.fuel - period_start_fuel.front()) > tol * periods) {
    std::ostringstream s;
    s << "fuel does not return to f_0 = " << period_start_fuel.front() << " after a period (got "
      << state.fuel << ")";
    Broken(s.str());
  }
  for (double c : plan.amount) {
    if (c < -tol) Broken("a negative purchase");
  }
  for (std::size_t j = 0; j < legs.size(); ++j) r.cost_per_period += legs.price[j] * plan.amount[j];
  if (std::abs(r.cost_per_period - plan.cost) > 1e-7 * std::max(1.0, plan.cost)) {
    Broken("the purchases do not add up to the reported cost");
  }
  r.min_slack_margin = *std::min_element(r.slack_margin.begin(), r.slack_margin.end());
  return r;
}

}  // namespace vigil::fuel
