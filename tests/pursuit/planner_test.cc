// mobileAgentsAction (Algorithm 3.7), localSearch (Algorithm 3.8), the team dynamics (3.37-3.41),
// the step cost (3.52) and the central authority's knowledge (Algorithm 3.5).
#include <gtest/gtest.h>

#include <functional>

#include "core/pursuit/central_authority.h"
#include "core/pursuit/intruder_truth.h"
#include "core/pursuit/planner.h"
#include "tests/pursuit/pursuit_fixtures.h"

namespace vigil::pursuit {
namespace {

TEST(Dynamics, OverdueIntegralMatchesNumericIntegration) {
  for (double x0 : {3.0, 1.0, 0.0, -2.0}) {
    const double dt = 2.0;
    double num = 0.0;
    const int steps = 200000;
    for (int i = 0; i < steps; ++i)
      num += std::max(0.0, -(x0 - (i + 0.5) * dt / steps)) * dt / steps;
    EXPECT_NEAR(OverdueIntegral(x0, dt), num, 1e-6) << x0;
  }
}

TEST(Dynamics, LoiteringKeepsSlackResetAndFlyingArrivalResetsIt) {
  PursuitProblem p = testing::SmallProblem(testing::LineRoads(), 2);
  TeamState s = InitialState(p);
  const InterceptionModel none;
  // Agent 0 flies base -> 0 (10 at speed 20 = 0.5), agent 1 base -> 2 (1.5).
  StepOutcome a = ApplyStep(p, s, {0, 2}, none);
  EXPECT_DOUBLE_EQ(a.next.time, 0.5);
  EXPECT_DOUBLE_EQ(a.next.slack[0], 5.0);  // reset on arrival
  EXPECT_DOUBLE_EQ(a.next.slack[1], 4.5);
  // Agent 0 loiters at 0 (dwell 0.5); agent 1 keeps its destination.
  StepOutcome b = ApplyStep(p, a.next, {0, kKeep}, none);
  EXPECT_DOUBLE_EQ(b.next.time, 1.0);
  EXPECT_DOUBLE_EQ(b.next.slack[0], 5.0);  // held while loitering
  EXPECT_DOUBLE_EQ(b.next.slack[2], 4.0);
  EXPECT_EQ(b.next.agents[1].node, 2);
  // No deadline missed yet: the cost is the capture term only, beta * dt.
  EXPECT_NEAR(b.cost, p.beta * 0.5, 1e-12);
}

TEST(Dynamics, TeamActionsKeepAgentsInFlightAndNeverShareADestination) {
  PursuitProblem p = testing::SmallProblem(testing::SquareRoads(), 2);
  TeamState s = InitialState(p);
  s.agents[1] = {2, 3.0, false, 0.0};  // in flight to node 2 until t = 3
  const auto actions = TeamActions(p, s);
  ASSERT_EQ(actions.size(), 3u);  // nodes 0, 1, 3 (2 is taken, base only with fuel)
  for (const auto& a : actions) {
    EXPECT_EQ(a[1], kKeep);
    EXPECT_NE(a[0], 2);
  }
  s.agents[1].arrival = 0.0;
  EXPECT_EQ(TeamActions(p, s).size(), 4u * 3u);
}

// Brute force: minimum of (3.53) over every sequence, no pruning.
double BruteForce(const PursuitProblem& p, const TeamState& s, const InterceptionModel& im,
                  double t_end) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& a : TeamActions(p, s)) {
    const StepOutcome o = ApplyStep(p, s, a, im, t_end);
    const double rest = o.next.time >= t_end - kTimeEps ? 0.0 : BruteForce(p, o.next, im, t_end);
    best = std::min(best, o.cost + rest);
  }
  return best;
}

TEST(MobileAgentsAction, PruningKeepsTheOptimum) {
  PursuitProblem p = testing::SmallProblem(testing::SquareRoads(), 2);
  p.search_depth = 1.4;
  PlanRequest req;
  req.state = InitialState(p);
  req.state.slack = {1.0, 4.0, 0.5, 2.0};
  req.latest = {2, 0.0};
  std::size_t n_paths = 0;
  const InterceptionModel im = BuildInterception(p, req, {}, &n_paths);
  EXPECT_GT(n_paths, 0u);
  const PlanResult r = Solve({p, req}, {}, {});
  EXPECT_EQ(r.status, SolveStatus::kOptimal);
  EXPECT_NEAR(r.cost, BruteForce(p, req.state, im, p.search_depth), 1e-9);
  EXPECT_GT(r.stats.nodes_pruned, 0u);
  // localSearch explores a subset of the same sequences: never below the optimum.
  const PlanResult l = Solve({p, req}, {.planner = PlannerKind::kLocal}, {});
  EXPECT_TRUE(l.HasAnswer());
  EXPECT_GE(l.cost, r.cost - 1e-9);
}

TEST(MobileAgentsAction, TiesBrokenByTheSmallestFirstAction) {
  // The square seen from the base is symmetric about the diagonal 0-2: sending the single agent
  // to 1 or to 3 costs the same. The smaller index wins, whatever the enumeration order.
  PursuitProblem p = testing::SmallProblem(testing::SquareRoads(), 1);
  p.search_depth = 1.0;
  PlanRequest req;
  req.state = InitialState(p);
  req.state.agents[0] = {0, 0.0, false, 0.0};
  req.state.slack = {5.0, 0.1, 5.0, 0.1};
  const PlanResult r = Solve({p, req}, {}, {});
  ASSERT_EQ(r.action.size(), 1u);
  EXPECT_EQ(r.action[0], 1);
  const PlanResult again = Solve({p, req}, {}, {});
  EXPECT_EQ(again.action, r.action);
}

TEST(MobileAgentsAction, EqualCostsGoToTheMostUrgentStationaryAgentNotTheLowestIndex) {
  // A horizon shorter than every flight: no arrival and no overdue slack falls inside it and no
  // intruder is known, so staying (loitering at 0) and every flight cost the same. The lowest-index
  // rule would keep the agent at 0 for ever; the urgency rule sends it to the least slack (node 2).
  PursuitProblem p = testing::SmallProblem(testing::SquareRoads(), 1);
  p.search_depth = 0.05;
  PlanRequest req;
  req.state = InitialState(p);
  req.state.agents[0] = {0, 0.0, false, 0.0};
  req.state.slack = {5.0, 4.0, 2.0, 3.0};
  const PlanResult a = Solve({p, req}, {}, {});
  ASSERT_EQ(a.action.size(), 1u);
  EXPECT_EQ(a.action[0], 2);
  const PlanResult l = Solve({p, req}, {.planner = PlannerKind::kLocal, .seed = 3});
  ASSERT_EQ(l.action.size(), 1u);
  EXPECT_EQ(l.action[0], 2);
}

TEST(MobileAgentsAction, HugeHorizonHonoursTheStopCondition) {
  PursuitProblem p = testing::SmallProblem(testing::SquareRoads(), 2);
  p.search_depth = 1e6;
  PlanRequest req;
  req.state = InitialState(p);
  req.latest = {1, 0.0};
  p.paths.max_paths = 300;
  const PlanResult r = Solve({p, req}, {}, StopCondition::AfterWork(800));
  EXPECT_EQ(r.status, SolveStatus::kStopped);
  ASSERT_EQ(r.action.size(), 2u);
  for (int a : r.action) EXPECT_GE(a, 0);  // both agents were idle: both get a destination
  EXPECT_NE(r.action[0], r.action[1]);
  EXPECT_FALSE(r.plan.empty());
}

TEST(LocalSearch, HugeHorizonHonoursTheStopCondition) {
  PursuitProblem p = testing::SmallProblem(testing::SquareRoads(), 2);
  p.search_depth = 200.0;
  p.paths.max_paths = 300;
  PlanRequest req;
  req.state = InitialState(p);
  req.latest = {1, 0.0};
  const PlanResult r =
      Solve({p, req}, {.planner = PlannerKind::kLocal}, StopCondition::AfterWork(300));
  EXPECT_EQ(r.status, SolveStatus::kStopped);
  ASSERT_EQ(r.action.size(), 2u);
  EXPECT_NE(r.action[0], r.action[1]);
}

TEST(LocalSearch, SameSeedSameAnswer) {
  PursuitProblem p = testing::SmallProblem(testing::SquareRoads(), 2);
  PlanRequest req;
  req.state = InitialState(p);
  req.latest = {3, 0.0};
  const PlanOptions local{.planner = PlannerKind::kLocal, .seed = 42};
  const PlanResult a = Solve({p, req}, local);
  const PlanResult b = Solve({p, req}, local);
  EXPECT_EQ(a.action, b.action);
  EXPECT_DOUBLE_EQ(a.cost, b.cost);
}

TEST(IntruderTruth, AnIntruderAppearingUnderAnAgentIsDetectedNotCapturedButOneDrivingInIs) {
  // Line base(3) - 0 - 1 - 2; every intruder enters at node 1 (the only entry), an agent loiters
  // there the whole time. Entering is a detection at 1 and no capture; the intruder drives on,
  // and is captured when it drives back into 1 (or lost at the base through 0).
  const PursuitProblem p = testing::SmallProblem(testing::LineRoads(), 1);
  IntruderModel model = p.intruder;
  model.SetInitial({0.0, 1.0, 0.0, 0.0});
  model.Normalize();
  IntruderTruth truth(p.roads, model, 7);
  const std::vector<int> loitered{1};
  const auto first = truth.AdvanceTo(0.0, loitered);
  ASSERT_GE(first.size(), 2u);
  EXPECT_EQ(first[0].kind, IntruderEvent::Kind::kEnter);
  EXPECT_EQ(first[1].kind, IntruderEvent::Kind::kPass);
  EXPECT_EQ(first[1].node, 1);
  EXPECT_EQ(truth.captured(), 0);
  EXPECT_EQ(truth.LatestDetection(1), 0.0);
  // Long enough for several intruders: every capture is at node 1, never at an entry instant.
  const auto later = truth.AdvanceTo(200.0, loitered);
  EXPECT_GT(truth.captured(), 0);
  for (std::size_t i = 0; i < later.size(); ++i) {
    if (later[i].kind != IntruderEvent::Kind::kCaptured) continue;
    EXPECT_EQ(later[i].node, 1);
    ASSERT_GE(i, 2u);
    EXPECT_NE(later[i - 2].kind, IntruderEvent::Kind::kEnter)
        << "captured on entry at " << later[i].time;
  }
}

TEST(CentralAuthority, LatestDetectionEmptyQueriesAndStaleness) {
  CentralAuthority ca(2.0);
  ca.Update({{1, 1.0, 0.8}, {2, 1.0, std::nullopt}}, 1.0);
  EXPECT_EQ(ca.latest().node, 1);
  EXPECT_DOUBLE_EQ(ca.latest().time, 0.8);
  ASSERT_EQ(ca.empty_queries().size(), 1u);
  EXPECT_EQ(ca.empty_queries()[0].node, 2);
  // An older detection elsewhere is an empty query relative to the latest one.
  ca.Update({{3, 1.5, 0.5}}, 1.5);
  EXPECT_EQ(ca.latest().node, 1);
  EXPECT_EQ(ca.empty_queries().size(), 2u);
  // A newer detection replaces it and drops the queries made before it.
  ca.Update({{0, 2.0, 1.9}}, 2.0);
  EXPECT_EQ(ca.latest().node, 0);
  EXPECT_TRUE(ca.empty_queries().empty());
  // Stale after t_D + t_stale: the detection is dropped, recent queries are kept.
  ca.Update({{2, 3.0, std::nullopt}}, 3.0);
  EXPECT_EQ(ca.latest().node, 0);
  ca.Update({{3, 4.5, std::nullopt}}, 4.5);
  EXPECT_LT(ca.latest().node, 0);
  ASSERT_EQ(ca.empty_queries().size(), 2u);  // 3.0 and 4.5 are within t_stale of 4.5
  ca.Update({}, 5.5);
  ASSERT_EQ(ca.empty_queries().size(), 1u);  // 3.0 <= 5.5 - 2 is stale
  // A capture clears everything; the captured intruder's detection is not taken again.
  ca.Update({{1, 6.0, 5.9}}, 6.0);
  ca.OnCapture(1, 5.9);
  ca.Update({{1, 6.5, 5.9}}, 6.5);
  EXPECT_LT(ca.latest().node, 0);
}

}  // namespace
}  // namespace vigil::pursuit
