#pragma once
/// \file
/// Fuel purchases along a periodic schedule (seed §3.2.5.2, (3.29)-(3.34)), periodic version.
///
/// The seed fixes the fuel level at the first depot visit ((3.29) makes the vehicle arrive there
/// empty), so the cost of a tour depends on which depot it is read from. Here the arrival level
/// g_1 at the first depot visit is itself a variable and one period must end with the level it
/// started with: that is the problem whose solution, repeated, is the path (docs/seed-notes.md).
///
/// Two independent exact methods solve it and are cross-checked by the tests:
/// - SolvePurchasesExact(): a combinatorial "cheapest depot in the last tank" rule, O(m^2);
///   its optimality argument is in docs/fuel.md;
/// - SolvePurchasesLp(): the linear program (3.32)-(3.34) with the periodic closure, solved by
///   COIN-OR Clp.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/fuel/fuel_problem.h"

namespace vigil::fuel {

/// The depot visits of one period of a schedule: d_1..d_m, their prices, and the fuel a_j burnt
/// on the leg from d_j to d_{j+1} (a_m: from d_m back to d_1 in the next period).
struct DepotLegs {
  std::vector<std::size_t> visit_index;  ///< index in the schedule of the j-th depot visit
  std::vector<double> price;             ///< c_{d_j}
  std::vector<double> burn;              ///< a_j = f_c * Δt_j
  double capacity = 0.0;                 ///< F
  /// Fuel burnt from the start of the period (schedule index 0) to the first depot visit.
  double burn_before_first = 0.0;

  std::size_t size() const { return price.size(); }
};

/// One period of purchases.
struct PurchasePlan {
  bool feasible = false;
  std::string reason;          ///< why not, when !feasible
  std::vector<double> amount;  ///< Δf_j bought at the j-th depot visit
  double arrival_first = 0.0;  ///< g_1: fuel on arrival at the first depot visit
  double cost = 0.0;           ///< Σ c_j Δf_j per period (3.34)
};

/// Depot legs of the periodic schedule `visits` (locations of one period; the period closes with
/// the step from visits.back() to visits.front()). `travel` is FuelProblem::TravelTimes().
DepotLegs ExtractLegs(const FuelProblem& problem, const std::vector<int>& visits,
                      const Eigen::MatrixXd& travel);

/// Exact minimum-cost periodic purchases: each unit of fuel is bought at the cheapest depot
/// visited within the last F units of consumption before it is burnt (docs/fuel.md, proof).
PurchasePlan SolvePurchasesExact(const DepotLegs& legs);

/// The same problem as a linear program solved by COIN-OR Clp: variables g_1 and Δf_j,
/// arrival levels >= 0, levels after purchase <= F, Σ Δf_j = Σ a_j (periodic closure).
PurchasePlan SolvePurchasesLp(const DepotLegs& legs);

/// Arrival levels g_j implied by amounts Δf_j and g_1 (g_{j+1} = g_j + Δf_j - a_j).
std::vector<double> ArrivalLevels(const DepotLegs& legs, const PurchasePlan& plan);

}  // namespace vigil::fuel
