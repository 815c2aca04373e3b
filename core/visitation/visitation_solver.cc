#include "core/visitation/visitation_solver.h"

namespace vigil::visitation {

Validation SimulationOptions::Validate() const {
  if (!(horizon >= 0)) {  // also rejects NaN; +inf leaves max_steps as the only cap
    return FieldError{"simulation.horizon", "a time >= 0 (0 = automatic)", PrintNumber(horizon)};
  }
  if (max_steps == 0) return FieldError{"simulation.max_steps", "at least 1 step", "0"};
  return std::nullopt;
}

std::string VisitationOptions::SolverName() const {
  return method == VisitationMethod::kExact ? "exact" : heuristic.Name();
}

Validation VisitationOptions::Validate() const {
  if (method == VisitationMethod::kExact) return std::nullopt;
  if (heuristic.kind != HeuristicKind::kEarliestDeadline &&
      (heuristic.depth < 1 || heuristic.depth > kMaxDepth)) {
    return FieldError{"heuristic.depth",
                      "a lookahead of 1.." + std::to_string(kMaxDepth) + " steps",
                      std::to_string(heuristic.depth)};
  }
  return simulation.Validate();
}

VisitationResult Solve(const VisitationProblem& problem, const VisitationOptions& options,
                       const StopCondition& stop, const ProgressFn& progress) {
  VisitationResult r;
  r.solver = options.SolverName();
  if (r.RejectInvalid(problem.Validate()) || r.RejectInvalid(options.Validate())) return r;
  if (options.method == VisitationMethod::kExact) return SolveExact(problem, stop, progress);
  return SolveHeuristic(problem, options.heuristic, options.simulation, stop, progress);
}

}  // namespace vigil::visitation
