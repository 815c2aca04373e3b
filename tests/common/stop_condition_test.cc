#include "core/common/stop_condition.h"

#include <gtest/gtest.h>

#include <thread>

namespace vigil {
namespace {

TEST(StopCondition, DefaultNeverStops) {
  StopCondition c;
  for (int i = 0; i < 1000; ++i) EXPECT_FALSE(c.Charge());
  EXPECT_FALSE(c.HasBudget());
}

TEST(StopCondition, WorkBudgetStopsExactlyAtLimit) {
  auto c = StopCondition::AfterWork(10);
  for (int i = 0; i < 9; ++i) EXPECT_FALSE(c.Charge()) << i;
  EXPECT_TRUE(c.Charge());
  EXPECT_TRUE(c.ShouldStop());  // stays stopped
}

TEST(StopCondition, TimeBudgetEventuallyStops) {
  auto c = StopCondition::AfterSeconds(0.01);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  bool stopped = false;
  for (int i = 0; i < 200 && !stopped; ++i) stopped = c.ShouldStop();
  EXPECT_TRUE(stopped);
}

TEST(StopCondition, CancellationFlag) {
  std::atomic<bool> flag{false};
  auto c = StopCondition::AnyOf({StopCondition::OnFlag(&flag), StopCondition::AfterWork(1000000)});
  EXPECT_FALSE(c.ShouldStop());
  flag = true;
  EXPECT_TRUE(c.ShouldStop());
}

TEST(StopCondition, AnyOfKeepsEveryFlag) {
  // The former `And` kept two flags and silently dropped a third.
  std::atomic<bool> a{false}, b{false}, third{false};
  const auto ab = StopCondition::AnyOf({StopCondition::OnFlag(&a), StopCondition::OnFlag(&b)});
  const auto c = StopCondition::AnyOf({ab, StopCondition::OnFlag(&third)});
  EXPECT_FALSE(c.ShouldStop());
  third = true;
  EXPECT_TRUE(c.ShouldStop());
}

TEST(StopCondition, AnyOfTakesTheSmallestWorkBudget) {
  const auto c = StopCondition::AnyOf({StopCondition::AfterWork(10), StopCondition::AfterWork(3)});
  EXPECT_FALSE(c.Charge(2));
  EXPECT_TRUE(c.Charge(1));
}

TEST(StopCondition, CopiesShareTheWorkCounter) {
  auto c = StopCondition::AfterWork(4);
  StopCondition copy = c;
  c.Charge(2);
  copy.Charge(2);
  EXPECT_TRUE(c.ShouldStop());
}

}  // namespace
}  // namespace vigil
