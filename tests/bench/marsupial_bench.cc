// Speed of the marsupial solver (seed §5.2): one exact segment integral, and whole solves of
// Table 5.1 scenario A1 by number of starts and by grid size.
#include <benchmark/benchmark.h>

#include "core/marsupial/marsupial_solver.h"

namespace {

using namespace vigil::marsupial;

MarsupialProblem A1() {
  MarsupialProblem p;  // Table 5.1 A1 with v_p = w_p = s_p = 1 (sim/scenarios/marsupial/a1.json)
  p.carrier_start = vigil::Point2(-5.0, 20.0);
  p.carrier = {2.0, 0.5, 2.0};
  p.passenger = {1.0, 1.0, 1.0};
  return p;
}

void BM_MarsupialSegmentIntegral(benchmark::State& state) {
  double u = 0.1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(InverseDistanceIntegral(vigil::Point2(-5.0, 20.0), u, 2.0, 3.0));
    u += 1e-9;
  }
}
BENCHMARK(BM_MarsupialSegmentIntegral);

void BM_MarsupialSolveStarts(benchmark::State& state) {
  SolverOptions o;
  o.starts = static_cast<int>(state.range(0));
  o.grid = 8;
  for (auto _ : state) benchmark::DoNotOptimize(Solve(A1(), o).cost);
}
BENCHMARK(BM_MarsupialSolveStarts)->Arg(1)->Arg(4)->Arg(16)->Unit(benchmark::kMillisecond);

void BM_MarsupialSolveGrid(benchmark::State& state) {
  SolverOptions o;
  o.starts = 4;
  o.grid = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(Solve(A1(), o).cost);
}
BENCHMARK(BM_MarsupialSolveGrid)->Arg(4)->Arg(8)->Arg(16)->Unit(benchmark::kMillisecond);

/// `vigil marsupial` defaults (32 starts, grid 16, seed 1) on A1: Arg 1 = coarse to fine (the
/// default), 0 = every start on the full grid (the solver before coarse_to_fine).
void BM_MarsupialSolveDefaults(benchmark::State& state) {
  SolverOptions o;
  o.coarse_to_fine = state.range(0) == 1;
  MarsupialResult r;
  for (auto _ : state) r = Solve(A1(), o);
  state.counters["agreeing_starts"] = r.agreeing_starts;
  state.counters["evaluations"] = static_cast<double>(r.stats.nodes_expanded);
  state.counters["conditions_hold"] = r.conditions.Passed();
}
BENCHMARK(BM_MarsupialSolveDefaults)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
