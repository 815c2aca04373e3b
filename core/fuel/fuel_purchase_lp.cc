// The LP of the periodic purchase problem, solved with COIN-OR Clp (the independent second method
// the tests cross-check SolvePurchasesExact() against).
#include <ClpSimplex.hpp>
#include <CoinPackedMatrix.hpp>
#include <CoinPackedVector.hpp>

#include "core/fuel/fuel_purchase.h"

namespace vigil::fuel {

PurchasePlan SolvePurchasesLp(const DepotLegs& legs) {
  PurchasePlan plan;
  const auto m = static_cast<int>(legs.size());
  if (m == 0) {
    plan.reason = "the schedule visits no depot, so a period cannot be repeated";
    return plan;
  }
  const double cap = legs.capacity;
  // Columns: 0 = g_1 (arrival level at the first depot visit), 1..m = Δf_j.
  const int cols = m + 1;
  std::vector<double> col_lb(static_cast<std::size_t>(cols), 0.0);
  std::vector<double> col_ub(static_cast<std::size_t>(cols), cap);  // (3.33) and g_1 <= F
  std::vector<double> obj(static_cast<std::size_t>(cols), 0.0);
  for (int j = 0; j < m; ++j)
    obj[static_cast<std::size_t>(j + 1)] = legs.price[static_cast<std::size_t>(j)];

  CoinPackedMatrix matrix(false, 0, 0);
  std::vector<double> row_lb, row_ub;
  double burnt_before = 0.0;  // Σ_{k<j} a_k
  for (int j = 0; j < m; ++j) {
    // Arrival level at d_j: g_1 + Σ_{k<j} Δf_k - Σ_{k<j} a_k >= 0          (3.29)-(3.31), left
    // Level after buying at d_j: g_1 + Σ_{k<=j} Δf_k - Σ_{k<j} a_k <= F       (3.29)-(3.31), right
    CoinPackedVector arrive, after;
    arrive.insert(0, 1.0);
    after.insert(0, 1.0);
    for (int k = 0; k < j; ++k) {
      arrive.insert(k + 1, 1.0);
      after.insert(k + 1, 1.0);
    }
    after.insert(j + 1, 1.0);
    if (j > 0) {
      matrix.appendRow(arrive);
      row_lb.push_back(burnt_before);
      row_ub.push_back(COIN_DBL_MAX);
    }
    matrix.appendRow(after);
    row_lb.push_back(-COIN_DBL_MAX);
    row_ub.push_back(cap + burnt_before);
    burnt_before += legs.burn[static_cast<std::size_t>(j)];
  }
  // Periodic closure: one period buys exactly what it burns, so the level returns to g_1.
  CoinPackedVector closure;
  for (int j = 0; j < m; ++j) closure.insert(j + 1, 1.0);
  matrix.appendRow(closure);
  row_lb.push_back(burnt_before);
  row_ub.push_back(burnt_before);

  ClpSimplex model;
  model.setLogLevel(0);
  model.loadProblem(matrix, col_lb.data(), col_ub.data(), obj.data(), row_lb.data(), row_ub.data());
  model.dual();
  if (!model.isProvenOptimal()) {
    plan.reason = model.isProvenPrimalInfeasible() ? "the purchase LP is infeasible"
                                                   : "Clp did not prove optimality";
    return plan;
  }
  const double* x = model.primalColumnSolution();
  plan.arrival_first = x[0];
  plan.amount.assign(x + 1, x + cols);
  for (int j = 0; j < m; ++j) {
    plan.cost += legs.price[static_cast<std::size_t>(j)] * plan.amount[static_cast<std::size_t>(j)];
  }
  plan.feasible = true;
  return plan;
}

}  // namespace vigil::fuel
