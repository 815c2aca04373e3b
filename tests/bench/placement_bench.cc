// The placement study (seed §4.6): one run of `vigil place study` (a random instance placed
// exhaustively by the three schemes, then the roaming object's walk of 1000 steps), by n and g.
// 10^5 runs per row on 2 jobs take 10^5 x (time per run) / 2.
//   build/tests/vigil_bench --benchmark_filter=BM_PlacementStudyRun
#include <benchmark/benchmark.h>

#include "core/placement/study.h"

namespace {

using namespace vigil::placement;

/// Args: nodes n, agents g. One iteration = one study run (run index = iteration number, so the
/// instances differ; the same sequence every time).
void BM_PlacementStudyRun(benchmark::State& state) {
  StudyConfig config;
  config.nodes = static_cast<int>(state.range(0));
  config.agents = static_cast<int>(state.range(1));
  std::uint64_t run = 0;
  for (auto _ : state) {
    const StudyRun r = RunStudyInstance(config, 1, run++);
    benchmark::DoNotOptimize(r.all);
  }
}
BENCHMARK(BM_PlacementStudyRun)->ArgsProduct({{3, 4}, {1, 2, 3}})->Unit(benchmark::kMicrosecond);

}  // namespace
