#pragma once
/// \file
/// The status, message and statistics every vigil solver returns (Ceres' Summary habit): a caller
/// can always tell a proven answer from a best-effort one and from a search that was cut short.

#include <cstdint>
#include <string>
#include <string_view>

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
  double bound = 0.0;                ///< Best proven bound on the objective, when one exists.
};

/// Common head of every solver result: `Result` types derive from it and add their answer.
struct SolveSummary {
  SolveStatus status = SolveStatus::kFailed;
  std::string message;  ///< One line a person can read: why it ended.
  SolverStats stats;

  /// True for kOptimal and kFeasible: the answer fields are meaningful and satisfy the constraints.
  bool HasAnswer() const {
    return status == SolveStatus::kOptimal || status == SolveStatus::kFeasible;
  }
};

}  // namespace vigil
