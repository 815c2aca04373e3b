// Properties over seeded random instances (a few hundred, small): a heuristic's success replays
// without a missed deadline; no heuristic succeeds where the exact search proves infeasibility;
// the exact search's cycles are genuine; branch and bound decides like full enumeration.
#include <gtest/gtest.h>

#include "core/visitation/slack_dynamics.h"
#include "core/visitation/visitation_solver.h"
#include "tests/visitation/visitation_support.h"

namespace vigil::visitation {
namespace {

using testing::CyclicMargin;
using testing::RandomInstance;
using testing::ReplayMargin;

std::vector<int> Visits(const VisitationResult& r) {
  std::vector<int> v;
  for (const auto& s : r.steps) v.push_back(s.to);
  return v;
}

TEST(VisitationProperties, HeuristicsAndExactSearchAgree) {
  const std::vector<std::string> names = {"edf", "mm1", "ms1", "mm2", "ms2", "mm3", "ms3"};
  int feasible = 0, infeasible = 0, heuristic_successes = 0;
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    const int n = 3 + static_cast<int>(seed % 4);  // 3..6 objects
    const VisitationProblem p = RandomInstance(seed, n, 0.6, 1.6);
    ASSERT_FALSE(p.Validate().has_value());
    const VisitationResult exact = Solve(p, {.method = VisitationMethod::kExact});
    ASSERT_TRUE(exact.status == SolveStatus::kOptimal || exact.status == SolveStatus::kInfeasible)
        << seed << ": " << exact.message;
    if (exact.status == SolveStatus::kOptimal) {
      ++feasible;
      ASSERT_TRUE(exact.regime.has_value());
      EXPECT_GE(CyclicMargin(p, exact.regime->cycle), -kSlackTolerance) << seed;
      EXPECT_NEAR(CyclicMargin(p, exact.regime->cycle), exact.margin, 1e-9) << seed;
      std::vector<int> twice = exact.regime->cycle;
      twice.insert(twice.end(), exact.regime->cycle.begin(), exact.regime->cycle.end());
      EXPECT_GE(ReplayMargin(p, twice), -kSlackTolerance) << seed;
    } else {
      ++infeasible;
    }
    SimulationOptions o;
    o.horizon = 40 * p.MinDeadline();
    for (const auto& name : names) {
      const VisitationResult r = Solve(p, {.heuristic = *ParseHeuristic(name), .simulation = o});
      if (r.status == SolveStatus::kFeasible) {
        ++heuristic_successes;
        EXPECT_GE(ReplayMargin(p, Visits(r)), -kSlackTolerance) << seed << " " << name;
        if (r.regime) {
          // A proven success means a feasible cycle exists.
          EXPECT_EQ(exact.status, SolveStatus::kOptimal) << seed << " " << name;
        }
      }
      if (exact.status == SolveStatus::kInfeasible) {
        EXPECT_FALSE(r.regime.has_value()) << seed << " " << name;
      }
      if (r.status == SolveStatus::kFailed) {
        ASSERT_TRUE(r.failure.has_value());
        EXPECT_EQ(r.failure->step, static_cast<int>(r.steps.size()) + 1);
      }
    }
  }
  // The generator gives both kinds, so both branches above are exercised.
  EXPECT_GT(feasible, 30);
  EXPECT_GT(infeasible, 30);
  EXPECT_GT(heuristic_successes, 30);
}

TEST(VisitationProperties, PrunedLookaheadRunsLikeFullEnumeration) {
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const VisitationProblem p =
        RandomInstance(seed + 1000, 4 + static_cast<int>(seed % 3), 0.5, 1.5);
    SimulationOptions o;
    o.horizon = 15 * p.MinDeadline();
    for (const char* name : {"mm2", "ms2", "mm3", "ms3", "mm4", "ms4"}) {
      Heuristic pruned = *ParseHeuristic(name), full = pruned;
      full.prune = false;
      const auto a = Solve(p, {.heuristic = pruned, .simulation = o});
      const auto b = Solve(p, {.heuristic = full, .simulation = o});
      EXPECT_EQ(Visits(a), Visits(b)) << seed << " " << name;
      EXPECT_EQ(a.status, b.status);
      EXPECT_LE(a.stats.nodes_expanded, b.stats.nodes_expanded);
    }
  }
}

}  // namespace
}  // namespace vigil::visitation
