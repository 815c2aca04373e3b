// Properties over seeded random instances (a few hundred small ones): every reported tour replays
// within all bounds, the two purchase methods agree, the best tour is never worse than another
// tour found, the general cyclic search is never worse than the tour search, and the look-ahead
// pruning finds exactly the tours of the seed's pruning.
#include <gtest/gtest.h>

#include "core/fuel/tour_search.h"
#include "tests/fuel/fuel_test_util.h"

namespace vigil::fuel {
namespace {

constexpr int kInstances = 200;

TEST(FuelProperties, RandomInstances) {
  int feasible = 0, complete = 0;
  for (int seed = 0; seed < kInstances; ++seed) {
    FuelProblem p =
        testutil::RandomInstance(static_cast<std::uint64_t>(seed), 2 + seed % 3, 1 + seed % 2);
    ASSERT_FALSE(p.Validate().has_value()) << p.Validate()->ToString();
    SearchBounds bounds = testutil::RandomInstanceBounds();
    bounds.keep_tours = 100;
    const FuelResult r = Solve(p, bounds, StopCondition::AfterWork(20000));
    SCOPED_TRACE("seed " + std::to_string(seed) + ": " + r.message);
    if (r.status == SolveStatus::kInfeasible) {
      EXPECT_FALSE(r.best_tour.has_value());
      continue;
    }
    const auto travel = p.TravelTimes();
    if (r.best_tour) ++feasible;
    for (const auto& t : r.kept_tours) {
      // Every tour found satisfies (3.25)-(3.28), replays within all bounds and has the same
      // purchase cost from both methods.
      EXPECT_TRUE(SatisfiesContinuityAndClosure(p, t.visits, travel));
      const Replay replay = ReplaySchedule(p, t.visits, t.legs, t.plan);
      EXPECT_NEAR(replay.cost_per_period, t.plan.cost, 1e-7 * std::max(1.0, t.plan.cost));
      EXPECT_GE(replay.min_slack_margin, -1e-7);
      const PurchasePlan lp = SolvePurchasesLp(t.legs);
      ASSERT_TRUE(lp.feasible);
      EXPECT_NEAR(lp.cost, t.plan.cost, 1e-6 * std::max(1.0, t.plan.cost));
      // The best tour's cost rate is never above any other tour's.
      EXPECT_LE(r.best_tour->cost_rate, t.cost_rate + 1e-9);
    }
    if (r.best_tour) {
      EXPECT_EQ(r.best_tour->visits, r.kept_tours.front().visits);
      EXPECT_EQ(r.kept_tours.size(), std::min<std::uint64_t>(r.tours.found, 100));
    }
    if (r.status != SolveStatus::kStopped && !r.cycles.cut) {
      ++complete;
      // The cyclic search contains every tour of at most max_cycle_length visits as a rotation.
      if (r.best_tour && r.best_tour->visits.size() <= bounds.max_cycle_length) {
        ASSERT_TRUE(r.best_cycle.has_value());
        EXPECT_LE(r.best_cycle->cost_rate, r.best_tour->cost_rate + 1e-9);
      }
      // The seed's pruning alone (Algorithm 3.3) finds the same tours, exploring at least as many.
      SearchBounds seed_only = bounds;
      seed_only.lookahead = false;
      seed_only.max_cycle_length = 0;
      const FuelResult s = Solve(p, seed_only, StopCondition::AfterWork(200000));
      if (s.status != SolveStatus::kStopped) {
        EXPECT_EQ(s.tours.found, r.tours.found);
        EXPECT_GE(s.tours.explored, r.tours.explored);
        ASSERT_EQ(s.best_tour.has_value(), r.best_tour.has_value());
        if (s.best_tour) {
          EXPECT_EQ(s.best_tour->visits, r.best_tour->visits);
        }
      }
    }
  }
  // The generator must exercise both outcomes, or the properties above prove little.
  EXPECT_GT(feasible, kInstances / 5);
  EXPECT_GT(complete, kInstances / 2);
}

TEST(FuelProperties, CyclicScheduleCanBeatEveryTour) {
  // Found by the random search of docs/fuel.md: the best periodic schedule visits every object
  // at least twice, so it is no tour in the seed's sense (Definition 3.2.1 read with Alg. 3.2).
  FuelProblem p;
  p.objects = {{1, "S1", Point2(1, 7), 29.0}, {2, "S2", Point2(3, 6), 14.0}};
  p.depots = {{1, "D1", Point2(5, 1), 1.0}, {2, "D2", Point2(5, 8), 3.0}};
  p.vehicle = {1.0, 15.0, 1.0, 15.0};
  SearchBounds bounds;
  bounds.max_cycle_length = 10;
  const FuelResult r = Solve(p, bounds);
  ASSERT_EQ(r.status, SolveStatus::kOptimal) << r.message;
  ASSERT_TRUE(r.best_tour && r.best_cycle);
  EXPECT_TRUE(r.cycle_wins);
  EXPECT_LT(r.best_cycle->cost_rate, r.best_tour->cost_rate - 1e-6);
  for (int object = 0; object < 2; ++object) {
    EXPECT_GE(std::count(r.best_cycle->visits.begin(), r.best_cycle->visits.end(), object), 2);
  }
  EXPECT_EQ(r.Best(), &*r.best_cycle);
  EXPECT_TRUE(r.best_cycle->replay.has_value());
}

}  // namespace
}  // namespace vigil::fuel
