// SummarizePaths: the path belief the pursuit planner publishes (vigil/PursuitBelief).
#include <gtest/gtest.h>

#include <algorithm>

#include "core/pursuit/path_summary.h"
#include "core/pursuit/planner.h"
#include "tests/pursuit/pursuit_fixtures.h"

namespace vigil::pursuit {
namespace {

IntruderPath Path(std::vector<int> nodes, double p) {
  IntruderPath path;
  path.nodes = std::move(nodes);
  path.distance.assign(path.nodes.size(), 0.0);
  path.probability = p;
  return path;
}

TEST(PathSummary, MostProbableFirstTiesByNodesAndTheCapHolds) {
  PathSet set;
  set.origin_time = 4.5;
  set.truncated = true;
  // Two ties at 0.25: the lexicographically smaller node sequence ranks first, whatever the
  // set's order; node 2 is passed twice by one path and counts once.
  set.paths = {Path({1, 2, 3}, 0.25), Path({1, 0, 3}, 0.25), Path({1, 2, 1, 2}, 0.1),
               Path({1, 0, 1}, 0.4)};
  const PathSummary s = SummarizePaths(set, 3, 4);
  EXPECT_TRUE(s.generated);
  EXPECT_EQ(s.origin_node, 1);
  EXPECT_EQ(s.origin_time, 4.5);
  EXPECT_EQ(s.path_count, 4u);
  EXPECT_TRUE(s.truncated);
  ASSERT_EQ(s.top.size(), 3u);  // the cap
  EXPECT_EQ(s.top[0], (RankedPath{{1, 0, 1}, 0.4}));
  EXPECT_EQ(s.top[1], (RankedPath{{1, 0, 3}, 0.25}));
  EXPECT_EQ(s.top[2], (RankedPath{{1, 2, 3}, 0.25}));
  ASSERT_EQ(s.node_mass.size(), 4u);
  EXPECT_DOUBLE_EQ(s.node_mass[1], 1.0);         // every path starts at the detection
  EXPECT_DOUBLE_EQ(s.node_mass[0], 0.4 + 0.25);  // 1-0-1 and 1-0-3
  EXPECT_DOUBLE_EQ(s.node_mass[2], 0.25 + 0.1);  // 1-2-1-2 once
  EXPECT_DOUBLE_EQ(s.node_mass[3], 0.25 + 0.25);

  // The same paths in another order give the same summary.
  PathSet shuffled = set;
  std::reverse(shuffled.paths.begin(), shuffled.paths.end());
  const PathSummary r = SummarizePaths(shuffled, 3, 4);
  EXPECT_EQ(r.top, s.top);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(r.node_mass[i], s.node_mass[i], 1e-15);

  // A cap above |S| keeps every path; K = 0 none.
  EXPECT_EQ(SummarizePaths(set, 16, 4).top.size(), 4u);
  EXPECT_TRUE(SummarizePaths(set, 0, 4).top.empty());
}

TEST(PathSummary, OfGeneratedPathsSumsToAtMostOneAndIsDeterministic) {
  const RoadNetwork roads = testing::LineRoads();
  const IntruderModel model = IntruderModel::Uniform(roads, SpeedDistribution(10.0, 1.0));
  const PathSet set = GeneratePaths(roads, model, {1, 0.0}, {}, 3.5);
  ASSERT_GT(set.paths.size(), 2u);
  const PathSummary s = SummarizePaths(set, 2, roads.node_count());
  ASSERT_EQ(s.top.size(), 2u);
  EXPECT_GE(s.top[0].probability, s.top[1].probability);
  double all = 0.0;
  for (const auto& p : SummarizePaths(set, 1000, roads.node_count()).top) all += p.probability;
  EXPECT_LE(all, 1.0 + 1e-12);
  EXPECT_NEAR(all, set.Mass(), 1e-12);
  EXPECT_LE(s.top[0].probability + s.top[1].probability, all + 1e-15);
  for (const double m : s.node_mass) {
    EXPECT_GE(m, 0.0);
    EXPECT_LE(m, 1.0 + 1e-12);
  }
  EXPECT_EQ(SummarizePaths(set, 2, roads.node_count()), s);
}

TEST(PathSummary, ThePlannerCarriesItOnlyWhenAskedAndPlansTheSame) {
  // One agent on the line base - 0 - 1 - 2, an intruder seen at node 1.
  const PursuitProblem p = testing::SmallProblem(testing::LineRoads(), 1);
  PlanRequest req{InitialState(p), {1, 0.0}, {}};
  req.state.slack = {2.0, 1.0, 3.0};
  const PlanResult plain = Solve({p, req}, {}, {});
  EXPECT_FALSE(plain.belief.generated);
  req.belief_paths = 3;
  for (const PlannerKind kind : {PlannerKind::kAction, PlannerKind::kLocal}) {
    const PlanResult with = Solve({p, req}, {.planner = kind}, {});
    ASSERT_TRUE(with.belief.generated);
    EXPECT_EQ(with.belief.path_count, with.intruder_paths);
    EXPECT_EQ(with.belief.origin_node, 1);
    EXPECT_LE(with.belief.top.size(), 3u);
    EXPECT_FALSE(with.belief.top.empty());
    if (kind == PlannerKind::kAction) {
      EXPECT_EQ(with.action, plain.action);
      EXPECT_EQ(with.cost, plain.cost);
    }
  }
  // No detection: no path set, no summary.
  req.latest = {-1, 0.0};
  EXPECT_FALSE(Solve({p, req}, {}, {}).belief.generated);
}

}  // namespace
}  // namespace vigil::pursuit
