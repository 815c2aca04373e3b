// The replay (3.9), (3.23): reported schedules are checked against every bound, and a schedule
// that breaks one is a bug the replay refuses to pass.
#include "core/fuel/fuel_replay.h"

#include <gtest/gtest.h>

#include "core/fuel/tour_search.h"
#include "tests/fuel/fuel_test_util.h"

namespace vigil::fuel {
namespace {

TEST(FuelReplay, ValidScheduleReplaysWithMarginsAndPeriod) {
  const FuelProblem p = testutil::TwoObjectsOneDepot();
  const auto travel = p.TravelTimes();
  const std::vector<int> visits = {0, 2, 1, 2};  // A D B D: legs 10 and 10, period 20
  const auto priced = PriceSchedule(p, visits, travel);
  ASSERT_TRUE(priced.has_value());
  const Replay r = ReplaySchedule(p, visits, priced->legs, priced->plan, 3);
  EXPECT_NEAR(r.period, 20.0, 1e-12);
  EXPECT_NEAR(r.cost_per_period, 40.0, 1e-9);
  EXPECT_NEAR(r.slack_margin[0], 0.0, 1e-9);  // A's gap is the period, 20 = r_A
  EXPECT_GE(r.min_fuel, -1e-9);
  EXPECT_LE(r.max_fuel, 12.0 + 1e-9);
  EXPECT_EQ(r.samples.size(), 1u + 3u * 2u * visits.size());
  EXPECT_NEAR(r.samples.back().time, 60.0, 1e-9);
}

TEST(FuelReplay, MissedDeadlineIsABug) {
  FuelProblem p = testutil::TwoObjectsOneDepot();
  p.objects[0].deadline = 19.0;  // A's gap of 20 is now overdue
  const auto travel = p.TravelTimes();
  const std::vector<int> visits = {0, 2, 1, 2};
  const auto priced = PriceSchedule(p, visits, travel);
  ASSERT_TRUE(priced.has_value());
  EXPECT_THROW(ReplaySchedule(p, visits, priced->legs, priced->plan), std::logic_error);
  EXPECT_FALSE(SatisfiesContinuityAndClosure(p, visits, travel));
}

TEST(FuelReplay, OverfullTankOrEmptyTankIsABug) {
  const FuelProblem p = testutil::TwoObjectsOneDepot();
  const auto travel = p.TravelTimes();
  const std::vector<int> visits = {0, 2, 1, 2};
  auto priced = PriceSchedule(p, visits, travel);
  ASSERT_TRUE(priced.has_value());
  PurchasePlan overfull = priced->plan;
  overfull.arrival_first += 3.0;  // starts 3 higher: exceeds F after the purchase
  EXPECT_THROW(ReplaySchedule(p, visits, priced->legs, overfull), std::logic_error);
  PurchasePlan empty = priced->plan;
  empty.arrival_first -= 1.0;  // runs dry before the first depot
  EXPECT_THROW(ReplaySchedule(p, visits, priced->legs, empty), std::logic_error);
  PurchasePlan short_period = priced->plan;
  short_period.amount[0] -= 1.0;  // buys less than a period burns: not periodic
  short_period.cost -= 2.0;
  EXPECT_THROW(ReplaySchedule(p, visits, priced->legs, short_period), std::logic_error);
}

TEST(FuelReplay, ObjectNeverVisitedIsABug) {
  const FuelProblem p = testutil::TwoObjectsOneDepot();
  const auto travel = p.TravelTimes();
  const std::vector<int> visits = {0, 2};  // B never visited
  const auto priced = PriceSchedule(p, visits, travel);
  ASSERT_TRUE(priced.has_value());
  EXPECT_THROW(ReplaySchedule(p, visits, priced->legs, priced->plan), std::logic_error);
}

}  // namespace
}  // namespace vigil::fuel
