// Speed of the pursuit planners (seed §3.3): one decision of mobileAgentsAction (Algorithm 3.7)
// and of localSearch (Algorithm 3.8) on scenario A2 at the first decision of a mission, by search
// depth (x 0.1). `vigil sweep bench` prints the per-decision table over whole missions;
// BM_PursuitMission* fly whole missions (every decision of one run of a findings sweep, cost
// (t_mission^2, 1) as tests/pursuit/findings_test.cc).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>

#include "core/pursuit/planner.h"
#include "services/convert/pursuit_convert.h"
#include "sim/pursuit/pursuit_mission.h"
#include "sim/pursuit/pursuit_sweep.h"

namespace {

using namespace vigil::pursuit;

const vigil::convert::PursuitScenario& A2() {
  // Run from the repository root, or set VIGIL_SOURCE_DIR.
  const char* root = std::getenv("VIGIL_SOURCE_DIR");
  static const auto sc = vigil::convert::LoadPursuitScenario(std::string(root ? root : ".") +
                                                             "/sim/scenarios/pursuit-A2.json");
  return sc;
}

void Decide(benchmark::State& state, PlannerKind planner) {
  PursuitProblem p = A2().problem;
  p.search_depth = 0.1 * static_cast<double>(state.range(0));
  PlanRequest req;
  req.state = InitialState(p);
  req.latest = {0, 0.0};
  for (auto _ : state) benchmark::DoNotOptimize(Solve({p, req}, {.planner = planner}));
}

void BM_PursuitActionDecision(benchmark::State& state) { Decide(state, PlannerKind::kAction); }
BENCHMARK(BM_PursuitActionDecision)->DenseRange(3, 15, 3)->Unit(benchmark::kMillisecond);

void BM_PursuitLocalDecision(benchmark::State& state) { Decide(state, PlannerKind::kLocal); }
BENCHMARK(BM_PursuitLocalDecision)->DenseRange(3, 15, 3)->Unit(benchmark::kMillisecond);

// One whole mission of A2 per iteration (runs 1..8 of seed 1 in turn, as the sweep derives
// them), at search depth range(0) x 0.1.
void Mission(benchmark::State& state, PlannerKind planner) {
  PursuitProblem p = A2().problem;
  p.search_depth = 0.1 * static_cast<double>(state.range(0));
  p.beta = 900.0;
  p.gamma = 1.0;
  std::uint64_t run = 0;
  int decisions = 0;
  for (auto _ : state) {
    vigil::sim::PursuitMissionConfig config;
    config.planner = planner;
    config.seed = vigil::sim::SweepRunSeed(1, static_cast<int>(run++ % 8));
    const auto r = vigil::sim::RunPursuitMission(p, config);
    decisions += r.metrics.decisions;
    benchmark::DoNotOptimize(r.metrics.capture_index);
  }
  state.counters["decisions"] =
      benchmark::Counter(static_cast<double>(decisions), benchmark::Counter::kAvgIterations);
}

void BM_PursuitMissionAction(benchmark::State& state) { Mission(state, PlannerKind::kAction); }
BENCHMARK(BM_PursuitMissionAction)->Arg(3)->Arg(9)->Arg(15)->Unit(benchmark::kMillisecond);

void BM_PursuitMissionLocal(benchmark::State& state) { Mission(state, PlannerKind::kLocal); }
BENCHMARK(BM_PursuitMissionLocal)->Arg(15)->Unit(benchmark::kMillisecond);

}  // namespace
