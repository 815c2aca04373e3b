#pragma once
/// \file
/// The status, message and statistics every vigil solver returns (Ceres' Summary habit): a caller
/// can always tell a proven answer from a best-effort one and from a search that was cut short.
///
/// The one solver shape. Every area's entry point is
///
///     Result Solve(const Problem& problem, const Options& options,
///                  const StopCondition& stop = {}, const ProgressFn& progress = {});
///
/// with `Result` deriving from SolveSummary, `Problem::Validate()` and `Options::Validate()`
/// returning the first FieldError (field paths of the scenario file), and these promises, checked
/// for every solver by tests/common/solver_conformance_test.cc:
///  - an invalid problem or options gives kInvalid, and the message starts with the field path;
///  - a stop condition that has fired gives kStopped, with the best answer found so far (if any);
///  - the same problem, options and seed give the same answer;
///  - the message is never empty.

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <string_view>

#include "core/common/field_error.h"

namespace vigil {

/// How a solve ended.
enum class SolveStatus {
  kOptimal,     ///< Answer proven optimal (or, for a decision problem, proven feasible).
  kFeasible,    ///< An answer that satisfies every constraint; optimality not proven (heuristics).
  kInfeasible,  ///< Proven that no answer exists (complete search exhausted).
  kFailed,      ///< The method ran to completion without an answer; nothing is proven (heuristics).
  kStopped,     ///< The stop condition fired; the answer, if any, is the best found so far.
  kInvalid,     ///< The problem did not pass Validate(); see the message.
};

/// Stable lower-case name ("optimal", "feasible", ...) used in JSON output and recordings.
std::string_view SolveStatusName(SolveStatus status);

/// What a solver did, for reports and benchmarks.
struct SolverStats {
  std::uint64_t nodes_expanded = 0;  ///< Search nodes, states or candidate evaluations.
  std::uint64_t nodes_pruned = 0;    ///< Nodes cut by a bound or dominance rule.
  double wall_seconds = 0.0;         ///< Wall time spent in Solve().
  /// A proven lower bound on the objective (every solver minimises): no answer costs less. Set
  /// only when the solver proved it (an exhausted exact search: then it equals the answer's
  /// objective); NaN otherwise - a heuristic's cost is not a bound.
  double proven_bound = std::numeric_limits<double>::quiet_NaN();
};

/// What a solver reports while it runs (the core does no I/O; the caller draws progress).
struct SolveProgress {
  std::uint64_t done = 0;   ///< Work units done so far (states, partial schedules, starts).
  std::uint64_t total = 0;  ///< Work units expected; 0 = unknown.
};

/// Called by a solver now and then (every few thousand work units, or after each start).
using ProgressFn = std::function<void(const SolveProgress&)>;

/// Common head of every solver result: `Result` types derive from it and add their answer.
struct SolveSummary {
  SolveStatus status = SolveStatus::kFailed;
  std::string message;  ///< One line a person can read: why it ended.
  SolverStats stats;

  /// True for kOptimal and kFeasible: the answer fields are meaningful and satisfy the constraints.
  bool HasAnswer() const {
    return status == SolveStatus::kOptimal || status == SolveStatus::kFeasible;
  }

  /// When `error` holds a FieldError, marks this summary kInvalid with the error as the message
  /// ("field: expected ..., got ...") and returns true; otherwise returns false. Every Solve()
  /// starts with `if (r.RejectInvalid(problem.Validate()) || r.RejectInvalid(options.Validate()))`.
  bool RejectInvalid(const Validation& error) {
    if (!error) return false;
    status = SolveStatus::kInvalid;
    message = error->ToString();
    return true;
  }
};

}  // namespace vigil
