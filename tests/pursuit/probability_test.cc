// Interception probabilities (3.43)-(3.49) against Monte Carlo estimates of the same quantities.
#include <gtest/gtest.h>

#include <cmath>

#include "core/common/rng.h"
#include "core/pursuit/intruder_paths.h"
#include "core/pursuit/intruder_truth.h"
#include "tests/pursuit/pursuit_fixtures.h"

namespace vigil::pursuit {
namespace {

TEST(SpeedDistribution, PassProbabilityMatchesMonteCarlo) {
  const SpeedDistribution v(37.5, 1.57);
  Rng rng = MakeRng(11);
  const double d = 60.0;
  const struct {
    double ti, tf;
  } windows[] = {{0.0, 1.6}, {1.55, 1.62}, {1.6, 1.7}, {1.0, 3.0}, {2.0, 4.0}};
  const int samples = 200000;
  std::vector<double> speeds(samples);
  for (double& s : speeds) s = v.Sample(rng);
  for (const auto& w : windows) {
    int hits = 0;
    for (double s : speeds) {
      const double t = d / s;
      if (t >= w.ti && t <= w.tf) ++hits;
    }
    const double mc = static_cast<double>(hits) / samples;
    const double exact = v.PassProbability(d, w.ti, w.tf);
    // 4 standard errors of the estimate
    const double tol = 4.0 * std::sqrt(std::max(exact * (1 - exact), 1e-6) / samples) + 1e-4;
    EXPECT_NEAR(exact, mc, tol) << w.ti << ".." << w.tf;
    EXPECT_GE(exact, 0.0);
    EXPECT_LE(exact, 1.0);
  }
  // Printed (3.43) integrates a density over time and can exceed one; the intended quantity
  // cannot: a window covering every possible passing time has probability one.
  EXPECT_NEAR(v.PassProbability(d, 0.0, 1e9), 1.0, 1e-12);
}

TEST(SpeedDistribution, ConditionedOnPositiveSpeed) {
  const SpeedDistribution v(1.0, 1.0);  // a third of the raw normal mass is negative
  EXPECT_NEAR(v.ProbabilityBetween(0.0, std::numeric_limits<double>::infinity()), 1.0, 1e-12);
  Rng rng = MakeRng(3);
  for (int i = 0; i < 1000; ++i) EXPECT_GT(v.Sample(rng), 0.0);
}

// Monte Carlo of P(intruder passes a node of `loitered` in [t_i, t_f] before the base), walking
// the Markov chain from the detection with one speed per intruder.
double MonteCarloCapture(const RoadNetwork& roads, const IntruderModel& model, int start,
                         const std::vector<int>& loitered, double t_i, double t_f, int samples) {
  Rng rng = MakeRng(99);
  int hits = 0;
  for (int s = 0; s < samples; ++s) {
    const double v = model.speed().Sample(rng);
    int node = start;
    double t = 0.0;
    while (t <= t_f && !roads.IsBase(node)) {
      const int next = model.SampleNext(roads, node, rng);
      t += roads.RoadLength(node, next) / v;
      node = next;
      if (roads.IsBase(node) || t > t_f) break;
      if (t >= t_i && std::find(loitered.begin(), loitered.end(), node) != loitered.end()) {
        ++hits;
        break;
      }
    }
  }
  return static_cast<double>(hits) / samples;
}

TEST(Interception, CaptureProbabilityMatchesMonteCarloOnSquare) {
  const RoadNetwork roads = testing::SquareRoads();
  const IntruderModel model = IntruderModel::Uniform(roads, SpeedDistribution(10.0, 1.5));
  const Detection det{2, 0.0};
  const double t_f = 6.0;
  const PathSet paths = GeneratePaths(roads, model, det, {}, t_f + 1.0);
  EXPECT_NEAR(paths.Mass(), 1.0, 1e-12);
  const InterceptionModel im(paths, model.speed(), roads.node_count());
  const struct {
    std::vector<int> loitered;
    double ti, tf;
  } cases[] = {{{1}, 0.5, 1.5}, {{1}, 2.5, 3.5},       {{0}, 1.0, 3.0}, {{1, 3}, 0.0, 6.0},
               {{2}, 0.0, 6.0}, {{0, 1, 3}, 0.5, 4.0}, {{2}, 1.5, 2.5}};
  for (const auto& c : cases) {
    const double mc = MonteCarloCapture(roads, model, det.node, c.loitered, c.ti, c.tf, 100000);
    const double exact = im.CaptureProbability(c.loitered, c.ti, c.tf);
    EXPECT_NEAR(exact, mc, 0.008) << "window " << c.ti << ".." << c.tf;
    EXPECT_LE(exact, 1.0);
  }
}

TEST(Interception, RevisitsAndSeveralAgentsNeverExceedOne) {
  // A line walked back and forth: node 1 is passed again and again, and with agents loitering at
  // 0, 1 and 2 the printed sum of occurrences (3.46)-(3.49) exceeds one.
  const RoadNetwork roads = testing::LineRoads();
  const IntruderModel model = IntruderModel::Uniform(roads, SpeedDistribution(10.0, 3.0));
  const PathSet paths = GeneratePaths(roads, model, {1, 0.0}, {}, 12.0);
  const InterceptionModel im(paths, model.speed(), roads.node_count());
  double summed = 0.0;
  for (int node : {0, 1, 2}) summed += im.PassProbability(node, 0.0, 10.0);
  const double united = im.CaptureProbability({0, 1, 2}, 0.0, 10.0);
  EXPECT_GT(summed, 1.0);
  EXPECT_LE(united, 1.0);
  const double mc = MonteCarloCapture(roads, model, 1, {0, 1, 2}, 0.0, 10.0, 100000);
  EXPECT_NEAR(united, mc, 0.008);
  const double mc1 = MonteCarloCapture(roads, model, 1, {1}, 0.0, 10.0, 100000);
  EXPECT_NEAR(im.CaptureProbability({1}, 0.0, 10.0), mc1, 0.008);
}

TEST(Interception, WindowsAreMeasuredFromTheDetection) {
  const RoadNetwork roads = testing::LineRoads();
  const IntruderModel model = IntruderModel::Uniform(roads, SpeedDistribution(10.0, 1.0));
  const PathSet at0 = GeneratePaths(roads, model, {1, 0.0}, {}, 5.0);
  const PathSet at7 = GeneratePaths(roads, model, {1, 7.0}, {}, 12.0);
  const InterceptionModel a(at0, model.speed(), roads.node_count());
  const InterceptionModel b(at7, model.speed(), roads.node_count());
  EXPECT_NEAR(a.CaptureProbability({2}, 0.5, 1.5), b.CaptureProbability({2}, 7.5, 8.5), 1e-12);
  EXPECT_GT(a.CaptureProbability({2}, 0.5, 1.5), 0.4);
}

}  // namespace
}  // namespace vigil::pursuit
