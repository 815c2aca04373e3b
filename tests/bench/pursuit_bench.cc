// Speed of the pursuit planners (seed §3.3): one decision of mobileAgentsAction (Algorithm 3.7)
// and of localSearch (Algorithm 3.8) on scenario A2 at the first decision of a mission, by search
// depth (x 0.1). `vigil sweep bench` prints the per-decision table over whole missions.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>

#include "core/pursuit/planner.h"
#include "services/convert/pursuit_convert.h"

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

}  // namespace
