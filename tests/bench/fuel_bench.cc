// Tour search of seed §3.2 (Algorithms 3.2-3.4) as n + q grows, 3+1 up to 7+3: partial tours
// explored per second and total time, with the look-ahead pruning and with the seed's alone.
//   build/tests/vigil_bench --benchmark_filter=BM_Fuel
#include <benchmark/benchmark.h>

#include "core/common/rng.h"
#include "core/fuel/tour_search.h"

namespace {

using namespace vigil;
using namespace vigil::fuel;

/// A seeded instance whose deadlines allow a few rounds' worth of tours: objects and depots
/// uniform in a 10 x 10 square, every deadline 1.3 x the nearest-neighbour round through all
/// objects, endurance 0.7 x that round (so tours need one or two depot visits).
FuelProblem BenchInstance(std::size_t n, std::size_t q) {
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
  std::vector<bool> done(n, false);
  std::size_t at = 0;
  double round = 0.0;
  done[0] = true;
  for (std::size_t step = 1; step < n; ++step) {
    std::size_t next = 0;
    double best = 1e300;
    for (std::size_t j = 0; j < n; ++j) {
      const double d = (p.objects[j].position - p.objects[at].position).norm();
      if (!done[j] && d < best) best = d, next = j;
    }
    round += best;
    done[next] = true;
    at = next;
  }
  round += (p.objects[at].position - p.objects[0].position).norm();
  for (auto& o : p.objects) o.deadline = 1.3 * round;
  p.vehicle = {1.0, 0.7 * round, 1.0, 0.7 * round};
  p.bounds.max_cycle_length = 0;
  return p;
}

void RunSearch(benchmark::State& state, bool lookahead) {
  FuelProblem p = BenchInstance(static_cast<std::size_t>(state.range(0)),
                                static_cast<std::size_t>(state.range(1)));
  p.bounds.lookahead = lookahead;
  FuelResult r;
  for (auto _ : state) {
    r = Solve(p, StopCondition());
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
