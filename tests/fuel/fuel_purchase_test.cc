// Periodic fuel purchases (3.29)-(3.34): the exact combinatorial rule against COIN-OR Clp.
#include "core/fuel/fuel_purchase.h"

#include <gtest/gtest.h>

#include "core/common/rng.h"

namespace vigil::fuel {
namespace {

DepotLegs Legs(std::vector<double> price, std::vector<double> burn, double capacity) {
  DepotLegs l;
  l.price = std::move(price);
  l.burn = std::move(burn);
  l.capacity = capacity;
  for (std::size_t j = 0; j < l.price.size(); ++j) l.visit_index.push_back(j);
  return l;
}

// Levels implied by a plan stay in [0, F] and a period returns to its start.
void ExpectFeasible(const DepotLegs& legs, const PurchasePlan& plan) {
  ASSERT_TRUE(plan.feasible) << plan.reason;
  const auto g = ArrivalLevels(legs, plan);
  double total_bought = 0.0, total_burnt = 0.0;
  for (std::size_t j = 0; j < legs.size(); ++j) {
    EXPECT_GE(g[j], -1e-7) << "arrival level at visit " << j;
    EXPECT_LE(g[j] + plan.amount[j], legs.capacity + 1e-7) << "level after buying at visit " << j;
    EXPECT_GE(plan.amount[j], -1e-9);
    total_bought += plan.amount[j];
    total_burnt += legs.burn[j];
  }
  EXPECT_NEAR(total_bought, total_burnt, 1e-7);
}

TEST(FuelPurchase, HandExampleBuysTheTankFullAtTheCheapDepot) {
  // Cheap depot (1) then expensive (2): legs 11 and 19, tank 20 (fuel-two-prices, docs/fuel.md).
  const DepotLegs legs = Legs({2.0, 1.0}, {11.0, 19.0}, 20.0);
  for (const auto& plan : {SolvePurchasesExact(legs), SolvePurchasesLp(legs)}) {
    ExpectFeasible(legs, plan);
    EXPECT_NEAR(plan.cost, 40.0, 1e-7);
    EXPECT_NEAR(plan.amount[0], 10.0, 1e-7);
    EXPECT_NEAR(plan.amount[1], 20.0, 1e-7);
    EXPECT_NEAR(plan.arrival_first, 1.0, 1e-7);  // unique here: 0 <= g-1 and g+19 <= 20
  }
}

TEST(FuelPurchase, PeriodShorterThanTankBuysEverythingAtTheCheapest) {
  const DepotLegs legs = Legs({3.0, 1.5, 2.0}, {2.0, 3.0, 4.0}, 10.0);
  const auto plan = SolvePurchasesExact(legs);
  ExpectFeasible(legs, plan);
  EXPECT_NEAR(plan.amount[1], 9.0, 1e-12);
  EXPECT_NEAR(plan.cost, 13.5, 1e-12);
  EXPECT_NEAR(SolvePurchasesLp(legs).cost, 13.5, 1e-7);
}

TEST(FuelPurchase, PeriodicCostDoesNotDependOnWhereThePeriodIsRead) {
  // The seed's program (arrive empty at the first depot) gives different costs for rotations of
  // one schedule; the periodic problem does not.
  const DepotLegs a = Legs({2.0, 1.0, 4.0}, {7.0, 9.0, 6.0}, 10.0);
  const DepotLegs b = Legs({1.0, 4.0, 2.0}, {9.0, 6.0, 7.0}, 10.0);
  EXPECT_NEAR(SolvePurchasesExact(a).cost, SolvePurchasesExact(b).cost, 1e-9);
  EXPECT_NEAR(SolvePurchasesLp(a).cost, SolvePurchasesLp(b).cost, 1e-7);
}

TEST(FuelPurchase, LegLongerThanTheTankIsInfeasibleForBothMethods) {
  const DepotLegs legs = Legs({1.0, 2.0}, {5.0, 12.0}, 10.0);
  EXPECT_FALSE(SolvePurchasesExact(legs).feasible);
  EXPECT_FALSE(SolvePurchasesLp(legs).feasible);
  EXPECT_FALSE(SolvePurchasesExact(Legs({}, {}, 10.0)).feasible);
  EXPECT_FALSE(SolvePurchasesLp(Legs({}, {}, 10.0)).feasible);
}

TEST(FuelPurchase, ExactAndLpAgreeOnRandomLegs) {
  Rng rng = MakeRng(2026, 1);
  for (int trial = 0; trial < 400; ++trial) {
    const std::size_t m = 1 + rng() % 6;
    const double cap = 5.0 + 20.0 * Uniform01(rng);
    std::vector<double> price, burn;
    for (std::size_t j = 0; j < m; ++j) {
      // Prices from a small set make ties (the hard case for tie-breaking) common.
      price.push_back(trial % 2 ? 1.0 + static_cast<double>(rng() % 3)
                                : 0.5 + 4.0 * Uniform01(rng));
      burn.push_back(cap * (trial % 5 == 0 ? 1.0 : Uniform01(rng)));  // legs of exactly F too
    }
    const DepotLegs legs = Legs(price, burn, cap);
    const auto exact = SolvePurchasesExact(legs);
    const auto lp = SolvePurchasesLp(legs);
    ExpectFeasible(legs, exact);
    ExpectFeasible(legs, lp);
    EXPECT_NEAR(exact.cost, lp.cost, 1e-6 * std::max(1.0, lp.cost)) << "trial " << trial;
  }
}

}  // namespace
}  // namespace vigil::fuel
