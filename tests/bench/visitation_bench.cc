// Persistent visitation (seed §3.1): the k-step lookahead decision (n = 12 objects, k = 2..7),
// branch and bound against full enumeration, and the exact feasibility search (n = 4..10).
//   build/tests/vigil_bench --benchmark_filter=BM_Visitation
#include <benchmark/benchmark.h>

#include "core/common/rng.h"
#include "core/visitation/next_visit.h"
#include "core/visitation/random_problem.h"
#include "core/visitation/visitation_solver.h"

namespace {

using namespace vigil;
using namespace vigil::visitation;

/// A mid-mission state of a random 12-object instance: the agent at object 0, slacks in [0.3, 1] r.
NextVisitQuery DecisionState(std::uint64_t seed) {
  const VisitationProblem p = RandomVisitationProblem(seed, 12, 1.0, 2.0);
  NextVisitQuery q;
  q.deadlines = p.Deadlines();
  q.travel = p.TravelTimes();
  Rng rng = MakeRng(seed, 5);
  q.slack = q.deadlines;
  for (int j = 1; j < 12; ++j) q.slack(j) *= 0.3 + 0.7 * Uniform01(rng);
  q.current_object = 0;
  return q;
}

/// One iteration = 4 decisions from 4 random states. Args: depth k, kind (0 = max-min, 1 =
/// max-sum), prune (1 = branch and bound, 0 = full).
void BM_VisitationDecision(benchmark::State& state) {
  Heuristic h;
  h.depth = static_cast<int>(state.range(0));
  h.kind = state.range(1) == 0 ? HeuristicKind::kMaxMinSlack : HeuristicKind::kMaxSumSlack;
  h.prune = state.range(2) == 1;
  std::vector<NextVisitQuery> states;
  for (std::uint64_t s = 1; s <= 4; ++s) states.push_back(DecisionState(s));
  std::uint64_t nodes = 0;
  for (auto _ : state) {
    for (const auto& q : states) {  // one iteration = the same 4 decisions
      const NextVisitDecision d = DecideNextVisit(q, h);
      benchmark::DoNotOptimize(d.next);
      nodes += d.nodes;
    }
  }
  state.counters["nodes_per_decision"] =
      static_cast<double>(nodes) / static_cast<double>(4 * state.iterations());
  state.SetLabel(std::string(h.kind == HeuristicKind::kMaxMinSlack ? "mm" : "ms") +
                 std::to_string(h.depth) + (h.prune ? " pruned" : " full"));
}
BENCHMARK(BM_VisitationDecision)
    ->ArgsProduct({{2, 3, 4, 5, 6, 7}, {0, 1}, {1, 0}})
    ->Unit(benchmark::kMicrosecond);

/// Exact search over 8 seeded instances of n objects (a mix of feasible and infeasible); one
/// iteration solves all 8.
void BM_VisitationExact(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::vector<VisitationProblem> problems;
  for (std::uint64_t s = 1; s <= 8; ++s) problems.push_back(RandomVisitationProblem(s * 77 + n, n));
  int feasible = 0;
  std::uint64_t states = 0;
  for (auto _ : state) {
    feasible = 0;
    states = 0;
    for (const auto& p : problems) {
      const VisitationResult r = Solve(p, {.method = VisitationMethod::kExact});
      feasible += r.status == SolveStatus::kOptimal;
      states += r.stats.nodes_expanded;
    }
  }
  state.counters["feasible_of_8"] = feasible;
  state.counters["states_per_instance"] = static_cast<double>(states) / 8.0;
}
BENCHMARK(BM_VisitationExact)->DenseRange(4, 10)->Unit(benchmark::kMillisecond);

/// One exact search per iteration on RandomVisitationProblem(seed = Arg, n, lo, hi).
void ExactRandom(benchmark::State& state, int n, double lo, double hi) {
  const auto seed = static_cast<std::uint64_t>(state.range(0));
  const VisitationProblem p = RandomVisitationProblem(seed, n, lo, hi);
  VisitationResult r;
  for (auto _ : state) r = Solve(p, {.method = VisitationMethod::kExact});
  state.counters["states"] = static_cast<double>(r.stats.nodes_expanded);
  state.counters["feasible"] = r.status == SolveStatus::kOptimal;
}

/// Instances near the feasibility boundary (deadlines 0.4-1.4 x n x mean travel time), one per
/// iteration: Arg = seed, n = 9. Seed 1 is the instance that was undecided after 25 s with the
/// 1024-state scan window (docs/measurements.md, "Solvers"); it is infeasible.
void BM_VisitationExactHard(benchmark::State& state) { ExactRandom(state, 9, 0.4, 1.4); }
BENCHMARK(BM_VisitationExactHard)->Arg(1)->Arg(4)->Iterations(1)->Unit(benchmark::kMillisecond);

/// The two n = 10 instances of the generator (deadlines 0.5-1.0 x n x mean travel time) that took
/// the longest of the 560-instance survey (docs/measurements.md, "Solvers"): Arg = seed 1, 14;
/// both infeasible.
void BM_VisitationExactHard10(benchmark::State& state) { ExactRandom(state, 10, 0.5, 1.0); }
BENCHMARK(BM_VisitationExactHard10)->Arg(1)->Arg(14)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
