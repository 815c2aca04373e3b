// The one Monte Carlo runner (sim/monte_carlo.h): every run once, cancellation, statistics.
#include "sim/monte_carlo.h"

#include <gtest/gtest.h>

#include <atomic>
#include <numeric>
#include <stdexcept>
#include <vector>

namespace vigil::sim {
namespace {

TEST(ParallelFor, RunsEveryIndexOnceWhateverTheThreads) {
  for (int threads : {1, 2, 5}) {
    for (std::size_t chunk : {std::size_t{1}, std::size_t{7}}) {
      std::vector<std::atomic<int>> hits(100);
      std::atomic<std::size_t> reported{0};
      MonteCarloOptions o;
      o.threads = threads;
      o.chunk = chunk;
      o.on_done = [&](std::size_t n) { reported += n; };
      const auto done = ParallelFor(hits.size(), o, [&](std::size_t r, int worker) {
        EXPECT_GE(worker, 0);
        EXPECT_LT(worker, threads);
        ++hits[r];
      });
      for (const auto& h : hits) EXPECT_EQ(h.load(), 1);
      EXPECT_EQ(std::accumulate(done.begin(), done.end(), 0), 100);
      EXPECT_EQ(reported.load(), 100u);
    }
  }
}

TEST(ParallelFor, CancellationLeavesTheRemainingRunsOut) {
  std::atomic<bool> cancel{false};
  MonteCarloOptions o;
  o.cancel = &cancel;
  const auto done = ParallelFor(10, o, [&](std::size_t r, int) {
    if (r == 3) cancel = true;
  });
  EXPECT_EQ(std::vector<char>(done.begin(), done.begin() + 4), std::vector<char>(4, 1));
  EXPECT_EQ(std::accumulate(done.begin(), done.end(), 0), 4);
}

TEST(ParallelFor, AnExceptionReachesTheCaller) {
  MonteCarloOptions o;
  o.threads = 2;
  EXPECT_THROW(ParallelFor(50, o,
                           [](std::size_t r, int) {
                             if (r == 17) throw std::runtime_error("run 17");
                           }),
               std::runtime_error);
}

TEST(Statistics, QuantileInterpolatesBetweenOrderStatistics) {
  const std::vector<double> v = {4, 1, 3, 2};
  EXPECT_DOUBLE_EQ(Quantile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(Quantile(v, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(Quantile(v, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(Quantile({}, 0.5), 0.0);
}

TEST(Statistics, MeanWithItsConfidenceInterval) {
  const MeanEstimate e = EstimateMean({1, 2, 3, 4});
  EXPECT_EQ(e.n, 4);
  EXPECT_DOUBLE_EQ(e.mean, 2.5);
  EXPECT_DOUBLE_EQ(e.sd, std::sqrt(5.0 / 3.0));
  EXPECT_DOUBLE_EQ(e.ci95, 1.96 * e.sd / 2.0);
  EXPECT_EQ(EstimateMean({7}).sd, 0.0);
  EXPECT_EQ(EstimateMean({}).n, 0);
}

}  // namespace
}  // namespace vigil::sim
