// The claims of seed §3.1.5-3.1.6 on the shipped scenarios of Table 3.1 (Figs. 3.1-3.4).
#include <gtest/gtest.h>

#include "core/visitation/visitation_solver.h"
#include "tests/visitation/visitation_support.h"

namespace vigil::visitation {
namespace {

using testing::CyclicMargin;
using testing::ReplayMargin;
using testing::Shipped;

VisitationResult RunHeuristic(const std::string& scenario, const std::string& name) {
  return Solve(Shipped(scenario), {.heuristic = *ParseHeuristic(name)});
}

std::vector<int> Visits(const VisitationResult& r) {
  std::vector<int> v;
  for (const auto& s : r.steps) v.push_back(s.to);
  return v;
}

TEST(SeedExamples, ExampleAEarliestDeadlineFailsAtStepSevenTwoStepMaxMinSucceeds) {
  const auto edf = RunHeuristic("A", "edf");
  ASSERT_EQ(edf.status, SolveStatus::kFailed);
  ASSERT_TRUE(edf.failure.has_value());
  EXPECT_EQ(edf.failure->step, 7);  // "fails after six steps"
  EXPECT_EQ(edf.steps.size(), 6u);
  EXPECT_GT(edf.failure->time, edf.steps.back().arrive);
  EXPECT_GE(ReplayMargin(Shipped("A"), Visits(edf)), 0.0);  // the six steps themselves are fine

  const auto mm2 = RunHeuristic("A", "mm2");
  EXPECT_EQ(mm2.status, SolveStatus::kFeasible);
  EXPECT_FALSE(mm2.failure.has_value());
  ASSERT_TRUE(mm2.regime.has_value());  // proven forever
  EXPECT_GE(ReplayMargin(Shipped("A"), Visits(mm2)), 0.0);
}

TEST(SeedExamples, ExampleBEarliestDeadlineSucceedsOneAndTwoStepFail) {
  const auto edf = RunHeuristic("B", "edf");
  EXPECT_EQ(edf.status, SolveStatus::kFeasible);
  EXPECT_TRUE(edf.regime.has_value());
  for (const char* name : {"mm1", "ms1", "mm2", "ms2"}) {
    const auto r = RunHeuristic("B", name);
    EXPECT_EQ(r.status, SolveStatus::kFailed) << name;
    EXPECT_TRUE(r.failure.has_value()) << name;
  }
}

TEST(SeedExamples, ExampleCZeroAndOneStepSucceedPeriodically) {
  for (const char* name : {"edf", "mm1", "ms1"}) {
    const auto r = RunHeuristic("C", name);
    EXPECT_EQ(r.status, SolveStatus::kFeasible) << name;
    ASSERT_TRUE(r.regime.has_value()) << name;
    EXPECT_GT(r.regime->period_steps, 0);
    EXPECT_GT(r.margin, 0.0) << name;
    // The regime really repeats: the state after the transient equals the state a period later.
    const auto& reg = *r.regime;
    const std::size_t a = static_cast<std::size_t>(reg.transient_steps);
    const std::size_t b = a + static_cast<std::size_t>(reg.period_steps);
    ASSERT_LT(b, r.steps.size() + 1);
    if (a > 0) {
      EXPECT_EQ(r.steps[a - 1].slack, r.steps[b - 1].slack) << name;
      EXPECT_EQ(r.steps[a - 1].to, r.steps[b - 1].to) << name;
    }
  }
  // §3.1.6: max-sum visits objects more often than max-min.
  const auto mm1 = RunHeuristic("C", "mm1"), ms1 = RunHeuristic("C", "ms1");
  EXPECT_GT(ms1.VisitRates(4).minCoeff(), mm1.VisitRates(4).minCoeff());
}

TEST(SeedExamples, LiteralOneStepFormulasCannotReproduceFigure34) {
  // (3.13) printed literally (destination before its reset) is nearest neighbour and fails on C.
  Heuristic literal = *ParseHeuristic("mm1");
  literal.final_visit = FinalVisit::kBeforeReset;
  EXPECT_EQ(Solve(Shipped("C"), {.heuristic = literal}).status, SolveStatus::kFailed);
}

TEST(SeedExamples, ExactSearchFindsEveryExampleFeasible) {
  for (const char* name : {"A", "B", "C"}) {
    const VisitationProblem p = Shipped(name);
    const auto r = Solve(p, {.method = VisitationMethod::kExact});
    ASSERT_EQ(r.status, SolveStatus::kOptimal) << name << ": " << r.message;
    ASSERT_TRUE(r.regime.has_value());
    const auto& cycle = r.regime->cycle;
    EXPECT_EQ(cycle.back(), p.StartIndex());
    // Independent check: the cycle repeated forever meets every deadline with the stated margin,
    // and replayed from x(0) for three periods no deadline is missed.
    EXPECT_NEAR(CyclicMargin(p, cycle), r.margin, 1e-9) << name;
    EXPECT_GE(r.margin, 0.0);
    std::vector<int> three;
    for (int k = 0; k < 3; ++k) three.insert(three.end(), cycle.begin(), cycle.end());
    EXPECT_GE(ReplayMargin(p, three), 0.0) << name;
    SimulationOptions o;
    o.horizon = 50 * r.regime->period_time;
    const auto replay = ReplayCycle(p, cycle, o, StopCondition());
    EXPECT_EQ(replay.status, SolveStatus::kFeasible) << name;
    EXPECT_FALSE(replay.failure.has_value());
  }
}

}  // namespace
}  // namespace vigil::visitation
