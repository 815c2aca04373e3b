// Long tour searches: deadlines of 1e6 allow tours of hundreds of thousands of visits. The
// enumerator is iterative (no recursion to overflow), every budget stops it, and `vigil tours`
// gives a search without a budget of its own a default one and says so.
#include <gtest/gtest.h>

#include <chrono>

#include "core/fuel/tour_search.h"
#include "tests/fuel/fuel_test_util.h"
#include "tests/support/test_support.h"

namespace vigil::fuel {
namespace {

/// fuel-two-prices (docs/fuel.md) with every deadline 1e6.
FuelProblem LongDeadlines() {
  FuelProblem p;
  p.objects = {
      {1, "A", Point2(0, 0), 1e6}, {2, "B", Point2(6, 0), 1e6}, {3, "C", Point2(6, 8), 1e6}};
  p.depots = {{1, "E", Point2(3, 4), 2.0}, {2, "K", Point2(0, 8), 1.0}};
  p.vehicle.speed = 1.0;
  p.vehicle.capacity = 20.0;
  p.vehicle.consumption_rate = 1.0;
  p.vehicle.initial_fuel = 20.0;
  return p;
}

TEST(TourSearchLimits, DeepSearchStopsOnATimeBudgetWithoutCrashing) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = Solve(LongDeadlines(), SearchBounds{}, StopCondition::AfterSeconds(1.0));
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.status, SolveStatus::kStopped) << r.message;
  EXPECT_TRUE(r.tours.cut);
  EXPECT_LT(s, 10.0) << "the budget of 1 s did not stop the search";
  EXPECT_GT(r.tours.explored, 1000u);
}

TEST(TourSearchLimits, DeepSearchStopsOnAWorkBudget) {
  const auto r = Solve(LongDeadlines(), SearchBounds{}, StopCondition::AfterWork(200000));
  EXPECT_EQ(r.status, SolveStatus::kStopped) << r.message;
  EXPECT_LE(r.tours.explored, 200001u);
}

TEST(TourSearchLimits, ToursCliReportsItsBudget) {
  test::ScratchDir dir("budget");
  auto text = test::ReadTextFile(test::SourcePath("sim/scenarios/fuel-two-prices.json"));
  for (std::size_t at; (at = text.find("\"deadline\": 31")) != std::string::npos;)
    text.replace(at, 14, "\"deadline\": 1e6");
  test::WriteTextFile(dir.File("long.json"), text);
  const auto r = test::RunVigil({"tours", dir.File("long.json"), "--quiet", "--time-budget", "2",
                                 "--json", dir.File("out.json")});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("time budget: 2 s (--time-budget)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("status: stopped"), std::string::npos) << r.out;
  // Without --time-budget or fuel.time_budget, the default applies and is printed.
  const auto d =
      test::RunVigil({"tours", test::SourcePath("sim/scenarios/fuel-two-prices.json"), "--quiet"});
  EXPECT_EQ(d.exit_code, 0) << d.err;
  EXPECT_NE(d.out.find("time budget: 60 s (default)"), std::string::npos) << d.out;
}

}  // namespace
}  // namespace vigil::fuel
