// Tour search of seed §3.2 (Algorithms 3.2-3.4) as n + q grows, 3+1 up to 7+3: partial tours
// explored per second and total time, with the look-ahead pruning and with the seed's alone.
//   build/tests/vigil_bench --benchmark_filter=BM_Fuel
#include <benchmark/benchmark.h>

#include <algorithm>

#include "core/common/rng.h"
#include "core/fuel/tour_search.h"

namespace {

using namespace vigil;
using namespace vigil::fuel;

/// A seeded instance whose deadlines allow a few rounds' worth of tours: objects and depots
/// uniform in a 10 x 10 square, every deadline `factor` x the nearest-neighbour round through all
/// objects, endurance 0.7 x that round (at least 2.2 x the farthest distance to a depot) (so tours
/// need one or two depot visits).
FuelProblem BenchInstance(std::size_t n, std::size_t q, double factor) {
  Rng rng = MakeRng(20261213, n * 16 + q);
  FuelProblem p;
  for (std::size_t i = 0; i < n; ++i) {
    p.objects.push_back({static_cast<std::uint32_t>(i + 1), "",
                         Point2(10 * Uniform01(rng), 10 * Uniform01(rng)), 0.0});
  }
  for (std::size_t k = 0; k < q; ++k) {
    p.depots.push_back({static_cast<std::uint32_t>(k + 1), "",
                        Point2(2 + 6 * Uniform01(rng), 2 + 6 * Uniform01(rng)),
                        1.0 + static_cast<double>(k)});
  }
  if (n == 0) return p;
  std::vector<char> done(n, 0);
  std::size_t at = 0;
  double round = 0.0;
  done[0] = 1;
  for (std::size_t step = 1; step < n; ++step) {
    std::size_t next = 0;
    double best = 1e300;
    for (std::size_t j = 0; j < n; ++j) {
      const double d = (p.objects[j].position - p.objects[at].position).norm();
      if (!done[j] && d < best) best = d, next = j;
    }
    round += best;
    done[next] = 1;
    at = next;
  }
  round += (p.objects[at].position - p.objects[0].position).norm();
  // Endurance: 0.7 rounds, but at least 2.2 x the farthest object-to-nearest-depot distance (so
  // no instance is infeasible by the one-line reason of SimpleInfeasibilityReason()).
  double reach = 0.0;
  for (const auto& o : p.objects) {
    double nearest = 1e300;
    for (const auto& d : p.depots) nearest = std::min(nearest, (d.position - o.position).norm());
    reach = std::max(reach, nearest);
  }
  const double fuel = std::max(0.7 * round, 2.2 * reach);
  for (auto& o : p.objects) o.deadline = factor * round;
  p.vehicle = {1.0, fuel, 1.0, fuel};
  return p;
}

/// The bench instance with the smallest deadline factor (1.1, 1.15, ...) that admits a tour, so
/// every size measures a search that finds something.
FuelProblem FeasibleInstance(std::size_t n, std::size_t q) {
  for (double factor = 1.1;; factor += 0.05) {
    FuelProblem p = BenchInstance(n, q, factor);
    if (Solve(p, {}, StopCondition::AfterWork(2000000)).best_tour || factor > 3.0) return p;
  }
}

void RunSearch(benchmark::State& state, bool lookahead) {
  FuelProblem p = FeasibleInstance(static_cast<std::size_t>(state.range(0)),
                                   static_cast<std::size_t>(state.range(1)));
  SearchBounds bounds;  // max_cycle_length 0: the tour search only
  bounds.lookahead = lookahead;
  FuelResult r;
  for (auto _ : state) {
    r = Solve(p, bounds);
    benchmark::DoNotOptimize(r.tours.found);
  }
  state.counters["tours"] = static_cast<double>(r.tours.found);
  state.counters["explored"] = static_cast<double>(r.tours.explored);
  state.counters["explored_per_s"] = benchmark::Counter(
      static_cast<double>(r.tours.explored) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
  state.counters["cost_rate"] = r.best_tour ? r.best_tour->cost_rate : 0.0;
  state.SetLabel(std::string(SolveStatusName(r.status)));
}

void BM_FuelTourSearch(benchmark::State& state) { RunSearch(state, true); }
void BM_FuelTourSearchSeedPruning(benchmark::State& state) { RunSearch(state, false); }

void Sizes(benchmark::internal::Benchmark* b) {
  for (auto [n, q] : {std::pair{3, 1}, {4, 1}, {4, 2}, {5, 2}, {6, 2}, {6, 3}, {7, 3}})
    b->Args({n, q});
  b->Unit(benchmark::kMillisecond);
}
BENCHMARK(BM_FuelTourSearch)->Apply(Sizes);
BENCHMARK(BM_FuelTourSearchSeedPruning)->Apply(Sizes);

}  // namespace
