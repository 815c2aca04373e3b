// Algorithm 3.6 (possible intruder paths) against hand-computed small graphs.
#include <gtest/gtest.h>

#include <map>

#include "core/pursuit/intruder_paths.h"
#include "tests/pursuit/pursuit_fixtures.h"

namespace vigil::pursuit {
namespace {

std::map<std::vector<int>, double> ByNodes(const PathSet& s) {
  std::map<std::vector<int>, double> m;
  for (const auto& p : s.paths) m[p.nodes] += p.probability;
  return m;
}

TEST(Paths, LineGraphTwoStepsByHand) {
  // base(3) - 0 - 1 - 2, roads of 10, speed 10 +/- 1 (band 7..13): from node 1 at time 0, every
  // road takes at least 10/13 = 0.77; t_f = 1.2 admits paths of two roads.
  const RoadNetwork roads = testing::LineRoads();
  const IntruderModel model = IntruderModel::Uniform(roads, SpeedDistribution(10.0, 1.0));
  const PathSet s = GeneratePaths(roads, model, {1, 0.0}, {}, 1.2);
  const auto m = ByNodes(s);
  // 1 -> 0 (1/2) then 0 -> base (1/2) or 0 -> 1 (1/2); 1 -> 2 (1/2) then 2 -> 1 (1).
  const std::map<std::vector<int>, double> expected = {
      {{1, 0, 3}, 0.25}, {{1, 0, 1}, 0.25}, {{1, 2, 1}, 0.5}};
  ASSERT_EQ(m.size(), expected.size());
  for (const auto& [nodes, p] : expected) EXPECT_NEAR(m.at(nodes), p, 1e-12);
  EXPECT_NEAR(s.Mass(), 1.0, 1e-12);
  EXPECT_FALSE(s.empty_queries_ignored);
  // Distances along the path.
  for (const auto& p : s.paths)
    EXPECT_DOUBLE_EQ(p.distance.back(), 10.0 * static_cast<double>(p.nodes.size() - 1));
}

TEST(Paths, MarkovConditionalsNotEvenSplits) {
  const RoadNetwork roads = testing::LineRoads();
  IntruderModel model = IntruderModel::Uniform(roads, SpeedDistribution(10.0, 1.0));
  model.SetTransition(roads, 1, 0, 3.0);
  model.SetTransition(roads, 1, 2, 1.0);
  model.Normalize();
  const auto m = ByNodes(GeneratePaths(roads, model, {1, 0.0}, {}, 0.5));
  EXPECT_NEAR(m.at({1, 0}), 0.75, 1e-12);
  EXPECT_NEAR(m.at({1, 2}), 0.25, 1e-12);
}

TEST(Paths, EmptyQueryPrunesAndMassIsRenormalised) {
  // Node 2 queried empty at time 5: the intruder would have reached it by 10/7 = 1.43 at the
  // slowest credible speed, so 1 -> 2 is impossible; the printed 1/|Gamma| re-split is replaced by
  // truncation and renormalisation of the Markov prior: 1 -> 0 keeps all the mass, split by the
  // chain's next step (here the likelihood of the query is 0 or 1, so this is also Bayes' rule).
  const RoadNetwork roads = testing::LineRoads();
  const IntruderModel model = IntruderModel::Uniform(roads, SpeedDistribution(10.0, 1.0));
  const PathSet s = GeneratePaths(roads, model, {1, 0.0}, {{2, 5.0}}, 1.2);
  const auto m = ByNodes(s);
  const std::map<std::vector<int>, double> expected = {{{1, 0, 3}, 0.5}, {{1, 0, 1}, 0.5}};
  ASSERT_EQ(m.size(), expected.size());
  for (const auto& [nodes, p] : expected) EXPECT_NEAR(m.at(nodes), p, 1e-12);
  // A query too early to rule anything out (before the slowest arrival) prunes nothing.
  EXPECT_EQ(ByNodes(GeneratePaths(roads, model, {1, 0.0}, {{2, 1.0}}, 1.2)).size(), 3u);
}

TEST(Paths, AllBranchesContradictedFallsBackToTheModel) {
  // Both neighbours of node 1 queried empty long after the intruder must have passed one of them:
  // the observations contradict the model; the set keeps mass one (model alone) and says so.
  const RoadNetwork roads = testing::LineRoads();
  const IntruderModel model = IntruderModel::Uniform(roads, SpeedDistribution(10.0, 1.0));
  const PathSet s = GeneratePaths(roads, model, {1, 0.0}, {{0, 9.0}, {2, 9.0}}, 1.2);
  EXPECT_TRUE(s.empty_queries_ignored);
  EXPECT_NEAR(s.Mass(), 1.0, 1e-12);
  EXPECT_EQ(s.paths.size(), 3u);
}

TEST(Paths, MassConservedOnRandomDepths) {
  const RoadNetwork roads = testing::SquareRoads();
  const IntruderModel model = IntruderModel::Uniform(roads, SpeedDistribution(10.0, 2.0));
  for (double t_f = 0.5; t_f < 6.0; t_f += 0.7) {
    for (int start = 0; start < 4; ++start) {
      const PathSet s = GeneratePaths(roads, model, {start, 0.0}, {{(start + 1) % 4, 3.0}}, t_f);
      EXPECT_NEAR(s.Mass(), 1.0, 1e-12) << t_f << " " << start;
      for (const auto& p : s.paths) {
        // complete: at the base, or the earliest arrival at the last node is past t_f
        const bool at_base = roads.IsBase(p.nodes.back());
        EXPECT_TRUE(at_base || p.distance.back() / model.speed().MaxSpeed() >= t_f - 1e-12);
      }
    }
  }
}

TEST(Paths, CutByMaxPathsKeepsMass) {
  const RoadNetwork roads = testing::SquareRoads();
  const IntruderModel model = IntruderModel::Uniform(roads, SpeedDistribution(10.0, 2.0));
  PathOptions opt;
  opt.max_paths = 10;
  const PathSet s = GeneratePaths(roads, model, {2, 0.0}, {}, 50.0, opt);
  EXPECT_TRUE(s.truncated);
  EXPECT_NEAR(s.Mass(), 1.0, 1e-12);
}

TEST(Roads, GabrielGraphOfASquareIsItsSides) {
  // The diagonals of a square have the other corners on their diameter circle: not Gabriel edges.
  const auto e = GabrielGraph({Point2(0, 0), Point2(1, 0), Point2(1, 1), Point2(0, 1)});
  const std::vector<std::pair<int, int>> expected = {{0, 1}, {0, 3}, {1, 2}, {2, 3}};
  EXPECT_EQ(e, expected);
}

}  // namespace
}  // namespace vigil::pursuit
