#pragma once
/// \file
/// Runs a visitation heuristic (seed §3.1.5) as a simulation of the slack dynamics (3.5)-(3.9):
/// from x(0) = r at the start object, step after step to a time horizon, stopping at the first
/// missed deadline. Detects the periodic regime of Theorem 3.1.3 / §3.1.6: the heuristics are
/// functions of the post-visit state (p(k), x(k)), so once that state recurs exactly the run
/// repeats forever, and success is proven for all time.

#include <cstddef>
#include <vector>

#include "core/common/field_error.h"
#include "core/common/solve_status.h"
#include "core/common/stop_condition.h"
#include "core/visitation/heuristic.h"
#include "core/visitation/visitation_problem.h"
#include "core/visitation/visitation_result.h"

namespace vigil::visitation {

struct SimulationOptions {
  /// Time to simulate. <= 0 = automatic: up to 20 x the largest deadline, but once the run is
  /// periodic only until three periods past the transient (at least 10 x the least deadline).
  double horizon = 0;
  std::size_t max_steps = 1000000;  ///< Safety cap on the number of steps.
  bool stop_at_period = false;      ///< Stop as soon as the periodic regime is found.

  /// Field paths under `simulation.`: a horizon >= 0 (not NaN), at least one step.
  Validation Validate() const;
};

/// The longest simulation horizon `options` asks for on `problem` (resolves the default).
double ResolveHorizon(const VisitationProblem& problem, const SimulationOptions& options);

/// Runs `heuristic` (the building block of visitation::Solve, visitation_solver.h, which callers
/// use). kFailed with `failure` at the first missed deadline; kFeasible otherwise (proven forever
/// when `regime` is set); kStopped when `stop` fired. stats.nodes_expanded sums the lookahead
/// nodes of every decision, nodes_pruned the subtrees cut. `progress` gets the steps simulated.
VisitationResult SolveHeuristic(const VisitationProblem& problem, const Heuristic& heuristic,
                                const SimulationOptions& options, const StopCondition& stop,
                                const ProgressFn& progress = {});

/// Replays the closed walk `cycle` (object indices; the last one is where the walk starts and
/// ends, normally the start object) over and over from x(0), with the same bookkeeping as a
/// heuristic run: a check that a claimed cycle meets every deadline, and its slack trace.
VisitationResult ReplayCycle(const VisitationProblem& problem, const std::vector<int>& cycle,
                             const SimulationOptions& options, const StopCondition& stop);

}  // namespace vigil::visitation
