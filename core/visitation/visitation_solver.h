#pragma once
/// \file
/// The interface every visitation solver shares (OMPL/Ceres shape): the heuristics of seed §3.1.5
/// run as simulations (HeuristicSolver) and the exact feasibility search (ExactSolver) take the
/// same problem and stop condition and return the same result type.

#include <string>

#include "core/common/stop_condition.h"
#include "core/visitation/visitation_problem.h"
#include "core/visitation/visitation_result.h"

namespace vigil::visitation {

class VisitationSolver {
 public:
  virtual ~VisitationSolver() = default;
  /// "edf", "mm2", "exact", ...
  virtual std::string Name() const = 0;
  /// Solves `problem` (status kInvalid with the field message when it fails Validate()).
  virtual VisitationResult Solve(const VisitationProblem& problem,
                                 const StopCondition& stop) const = 0;
};

}  // namespace vigil::visitation
