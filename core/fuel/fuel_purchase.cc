#include "core/fuel/fuel_purchase.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace vigil::fuel {

namespace {

double Tolerance(const DepotLegs& legs) { return 1e-9 * std::max(1.0, legs.capacity); }

/// Checks the leg lengths (3.26, 3.28) shared by both methods; empty when they fit in one tank.
std::string LegProblem(const DepotLegs& legs) {
  if (legs.size() == 0) return "the schedule visits no depot, so a period cannot be repeated";
  for (std::size_t j = 0; j < legs.size(); ++j) {
    if (legs.burn[j] > legs.capacity + Tolerance(legs)) {
      std::ostringstream s;
      s << "depot leg " << j + 1 << " burns " << legs.burn[j] << " > capacity " << legs.capacity;
      return s.str();
    }
  }
  return "";
}

/// Lowest feasible g_1 for the amounts in `plan`, and whether the levels then stay in [0, F].
bool FitArrivalLevel(const DepotLegs& legs, PurchasePlan* plan) {
  double prefix = 0.0, lowest = 0.0;
  std::vector<double> p(legs.size());
  for (std::size_t j = 0; j < legs.size(); ++j) {
    p[j] = prefix;
    lowest = std::max(lowest, -prefix);
    prefix += plan->amount[j] - legs.burn[j];
  }
  plan->arrival_first = lowest;
  for (std::size_t j = 0; j < legs.size(); ++j) {
    if (lowest + p[j] + plan->amount[j] > legs.capacity + Tolerance(legs)) return false;
  }
  return std::abs(prefix) <= Tolerance(legs) * static_cast<double>(legs.size() + 1);
}

}  // namespace

DepotLegs ExtractLegs(const FuelProblem& problem, const std::vector<int>& visits,
                      const Eigen::MatrixXd& travel) {
  DepotLegs legs;
  legs.capacity = problem.vehicle.capacity;
  const std::size_t len = visits.size();
  std::vector<double> arrive(len + 1, 0.0);  // arrival time at index k; arrive[len] = period
  for (std::size_t k = 0; k < len; ++k) {
    arrive[k + 1] = arrive[k] + travel(visits[k], visits[(k + 1) % len]);
  }
  for (std::size_t k = 0; k < len; ++k) {
    if (!problem.IsDepot(visits[k])) continue;
    legs.visit_index.push_back(k);
    legs.price.push_back(problem.Price(visits[k]));
  }
  const double fc = problem.vehicle.consumption_rate;
  const std::size_t m = legs.visit_index.size();
  for (std::size_t j = 0; j < m; ++j) {
    const double from = arrive[legs.visit_index[j]];
    const double to =
        j + 1 < m ? arrive[legs.visit_index[j + 1]] : arrive[len] + arrive[legs.visit_index[0]];
    legs.burn.push_back(fc * (to - from));
  }
  if (m > 0) legs.burn_before_first = fc * arrive[legs.visit_index[0]];
  return legs;
}

std::vector<double> ArrivalLevels(const DepotLegs& legs, const PurchasePlan& plan) {
  std::vector<double> g(legs.size());
  double level = plan.arrival_first;
  for (std::size_t j = 0; j < legs.size(); ++j) {
    g[j] = level;
    level += plan.amount[j] - legs.burn[j];
  }
  return g;
}

PurchasePlan SolvePurchasesExact(const DepotLegs& legs) {
  PurchasePlan plan;
  plan.reason = LegProblem(legs);
  if (!plan.reason.empty()) return plan;
  const std::size_t m = legs.size();
  plan.amount.assign(m, 0.0);
  // Consumption coordinate of each depot visit in one period [0, A).
  std::vector<double> u(m, 0.0);
  for (std::size_t j = 1; j < m; ++j) u[j] = u[j - 1] + legs.burn[j - 1];
  const double total = u[m - 1] + legs.burn[m - 1];
  const double cap = legs.capacity;
  if (total >= cap) {
    // Fuel burnt at s (0 <= s < A) is bought at the cheapest visit in [s - F, s]. With F < A only
    // the visits of this period and of the previous one (shift -A) can lie in that window.
    struct Occurrence {
      double pos;
      std::size_t j;
    };
    std::vector<Occurrence> occ;
    std::vector<double> cuts = {0.0, total};
    for (std::size_t j = 0; j < m; ++j) {
      for (double pos : {u[j], u[j] - total}) {
        occ.push_back({pos, j});
        for (double c : {pos, pos + cap}) {
          if (c > 0.0 && c < total) cuts.push_back(c);
        }
      }
    }
    std::sort(cuts.begin(), cuts.end());
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
      const double len = cuts[k + 1] - cuts[k];
      if (len <= 0.0) continue;
      const double s = 0.5 * (cuts[k] + cuts[k + 1]);
      const Occurrence* best = nullptr;
      for (const auto& o : occ) {
        if (o.pos > s || o.pos < s - cap - Tolerance(legs)) continue;  // legs of ~F
        const double c = legs.price[o.j];
        if (best == nullptr || c < legs.price[best->j] ||
            (c == legs.price[best->j] && o.pos > best->pos)) {
          best = &o;
        }
      }
      if (best == nullptr) {  // cannot happen when every leg fits in the tank (checked above)
        plan.reason = "no depot within one tank of consumption coordinate " + PrintNumber(s);
        return plan;
      }
      plan.amount[best->j] += len;
    }
  } else {
    // The whole period fits in one tank: buy it all at the cheapest depot visited.
    std::size_t cheapest = 0;
    for (std::size_t j = 1; j < m; ++j) {
      if (legs.price[j] < legs.price[cheapest]) cheapest = j;
    }
    plan.amount[cheapest] = total;
  }
  for (std::size_t j = 0; j < m; ++j) plan.cost += legs.price[j] * plan.amount[j];
  if (!FitArrivalLevel(legs, &plan)) {
    plan.reason = "internal: purchases do not fit in the tank (bug in SolvePurchasesExact)";
    return plan;
  }
  plan.feasible = true;
  return plan;
}

}  // namespace vigil::fuel
