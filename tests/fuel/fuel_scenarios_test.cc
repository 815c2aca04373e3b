// The shipped fuel scenarios (sim/scenarios/fuel-*.json): best tour, cost rate and purchases as
// derived by hand in docs/fuel.md.
#include <gtest/gtest.h>

#include <map>

#include "core/fuel/tour_search.h"
#include "services/convert/fuel_convert.h"
#include "tests/fuel/fuel_test_util.h"
#include "tests/support/test_support.h"

namespace vigil::fuel {
namespace {

struct Expected {
  std::string file;
  std::vector<std::string> route;  // labels of one period, as reported (tie-break applied)
  double period, cost_rate, initial_fuel, slack_margin;
  std::map<std::string, double> per_depot;
};

std::vector<std::string> Labels(const FuelProblem& p, const std::vector<int>& v) {
  std::vector<std::string> out;
  for (int x : v) out.push_back(p.Label(x));
  return out;
}

void PrintTo(const Expected& e, std::ostream* os) { *os << e.file; }

class ShippedScenario : public ::testing::TestWithParam<Expected> {};

TEST_P(ShippedScenario, BestTourCostRateAndPurchasesMatchTheHandDerivation) {
  const Expected& e = GetParam();
  const auto sc = convert::LoadFuelScenario(vigil::test::SourcePath("sim/scenarios/" + e.file));
  const FuelResult r = Solve(sc.problem, sc.options);
  ASSERT_EQ(r.status, SolveStatus::kOptimal) << r.message;
  ASSERT_TRUE(r.best_tour.has_value());
  const PricedSchedule& t = *r.best_tour;
  EXPECT_EQ(Labels(sc.problem, t.visits), e.route);
  EXPECT_NEAR(t.duration, e.period, 1e-9);
  EXPECT_NEAR(t.cost_rate, e.cost_rate, 1e-9);
  std::map<std::string, double> bought;
  for (std::size_t j = 0; j < t.legs.size(); ++j) {
    bought[sc.problem.Label(t.visits[t.legs.visit_index[j]])] += t.plan.amount[j];
  }
  ASSERT_EQ(bought.size(), e.per_depot.size());
  for (const auto& [depot, amount] : e.per_depot) EXPECT_NEAR(bought[depot], amount, 1e-9) << depot;
  ASSERT_TRUE(t.replay.has_value());
  EXPECT_NEAR(t.replay->initial_fuel, e.initial_fuel, 1e-9);
  EXPECT_NEAR(t.replay->min_slack_margin, e.slack_margin, 1e-9);
  EXPECT_FALSE(r.cycle_wins);  // the general search (8 visits) finds nothing cheaper
  ASSERT_TRUE(r.best_cycle.has_value());
  EXPECT_NEAR(r.best_cycle->cost_rate, e.cost_rate, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(
    Fuel, ShippedScenario,
    ::testing::Values(
        // docs/fuel.md "fuel-two-prices": K covers 20 of the 30 units burnt per period.
        Expected{"fuel-two-prices.json",
                 {"A", "B", "E", "C", "K"},
                 30.0,
                 4.0 / 3.0,
                 12.0,
                 1.0,
                 {{"E", 10.0}, {"K", 20.0}}},
        // "fuel-cheap-detour": the rectangle A-B-C-K, everything bought at K.
        Expected{
            "fuel-cheap-detour.json", {"A", "B", "C", "K"}, 28.0, 1.0, 20.0, 2.0, {{"K", 28.0}}},
        // "fuel-far-cheap": K is never visitable; the triangle with E on its hypotenuse.
        Expected{"fuel-far-cheap.json", {"A", "B", "C", "E"}, 24.0, 2.0, 19.0, 1.0, {{"E", 24.0}}}),
    [](const auto& param_info) {
      std::string n = param_info.param.file.substr(0, param_info.param.file.find('.'));
      for (auto& c : n) c = c == '-' ? '_' : c;
      return n;
    });

TEST(ShippedScenarioTies, TwoPricesTiesAreRotationsAndReversalsOfOneSchedule) {
  // docs/fuel.md: every tour of rate 4/3 is A-B-E-C-K read from another object or backwards.
  auto sc =
      convert::LoadFuelScenario(vigil::test::SourcePath("sim/scenarios/fuel-two-prices.json"));
  sc.options.keep_tours = 1000;
  const FuelResult r = Solve(sc.problem, sc.options);
  const std::vector<int> forward = {0, 1, 3, 2, 4}, backward = {0, 4, 2, 3, 1};
  int ties = 0;
  for (const auto& t : r.kept_tours) {
    if (t.cost_rate > 4.0 / 3.0 + 1e-9) break;
    ++ties;
    EXPECT_TRUE(testutil::SameCycle(t.visits, forward) || testutil::SameCycle(t.visits, backward));
  }
  EXPECT_EQ(ties, 6);  // 3 start objects x 2 directions
}

}  // namespace
}  // namespace vigil::fuel

namespace vigil::fuel {
namespace {

TEST(FuelStop, WorkBudgetCutsTheSearchAndKeepsTheBestSoFar) {
  const auto sc =
      convert::LoadFuelScenario(vigil::test::SourcePath("sim/scenarios/fuel-two-prices.json"));
  const FuelResult r = Solve(sc.problem, sc.options, StopCondition::AfterWork(120));
  EXPECT_EQ(r.status, SolveStatus::kStopped);
  EXPECT_TRUE(r.tours.cut);
  EXPECT_NE(r.message.find("search cut"), std::string::npos) << r.message;
  EXPECT_LE(r.tours.explored, 121u);
  if (r.best_tour) {
    EXPECT_TRUE(r.best_tour->replay.has_value());         // best so far is still replayed
    EXPECT_GE(r.best_tour->cost_rate, 4.0 / 3.0 - 1e-9);  // and never beats the true optimum
  }
}

}  // namespace
}  // namespace vigil::fuel
