#pragma once
/// \file
/// The one entry point of persistent visitation (the solver shape of core/common/solve_status.h):
/// the heuristics of seed §3.1.5 run as simulations of (3.5)-(3.9) and the exact feasibility
/// search of §3.1.3-3.1.4 take the same problem, options, stop condition and progress callback
/// and return the same result type.

#include <string>

#include "core/common/solve_status.h"
#include "core/common/stop_condition.h"
#include "core/visitation/exact_search.h"
#include "core/visitation/heuristic.h"
#include "core/visitation/heuristic_solver.h"
#include "core/visitation/visitation_problem.h"
#include "core/visitation/visitation_result.h"

namespace vigil::visitation {

enum class VisitationMethod {
  kHeuristic,  ///< simulate `heuristic` (§3.1.5) over the horizon of `simulation`
  kExact,      ///< decide feasibility exactly (§3.1.3-3.1.4, Algorithm 3.1 mended)
};

struct VisitationOptions {
  VisitationMethod method = VisitationMethod::kHeuristic;
  Heuristic heuristic;           ///< kHeuristic only
  SimulationOptions simulation;  ///< kHeuristic only

  /// "edf", "mm2", ... for a heuristic; "exact".
  std::string SolverName() const;
  /// Field paths `heuristic.depth`, `simulation.horizon`, `simulation.max_steps`.
  Validation Validate() const;
};

/// Solves `problem` with the method of `options`; see VisitationResult for what each status
/// means. kInvalid (field path first) when the problem or the options fail Validate().
VisitationResult Solve(const VisitationProblem& problem, const VisitationOptions& options,
                       const StopCondition& stop = {}, const ProgressFn& progress = {});

}  // namespace vigil::visitation
