#pragma once
/// \file
/// One placement entry point (§4.4.2, the solver shape of core/common/solve_status.h) over three
/// solvers, chosen by SolverOptions::kind:
///   - exhaustive: every placement of the g agents on the locations (with colocation, (n+|E|)^g
///     candidates); exact; reports every placement tied with the optimum. Placements that cannot
///     win or tie are skipped by two bounds: the cost of a greedy placement made first, and the
///     agents' least marginal costs (PlacementEvaluator::MinMarginal);
///   - greedy: agents in ascending variance, each put where it lowers the cost most given the
///     agents already placed (the seed's greedy for Fisher without colocation, exact there by
///     Propositions 4.4.1/4.4.2 and the rearrangement inequality);
///   - k-opt: from a start placement, repeatedly apply the best move of up to k agents to other
///     locations (k = 1: the seed's "switch a 1 and a 0" 2-opt) until no move improves.
/// Ties: costs within the problem's tie tolerance are equal. Among equal placements the exhaustive
/// solver returns the one with the most Fisher information (4.34) (so Theorem 4.4.4's inclusion
/// shows as identical one-agent placements even when misclassification scores tie), then the
/// lexicographically smallest assignment vector (agent 1's location first, locations numbered
/// nodes then edges). Greedy and k-opt keep the first best move found in that order.

#include <cstdint>
#include <vector>

#include "core/common/solve_status.h"
#include "core/common/stop_condition.h"
#include "core/placement/objective.h"

namespace vigil::placement {

enum class SolverKind { kExhaustive, kGreedy, kKOpt };

/// "exhaustive", "greedy", "kopt".
std::string SolverName(SolverKind s);

struct SolverOptions {
  SolverKind kind = SolverKind::kExhaustive;
  int k = 2;               ///< k-opt: most agents moved in one move (>= 1)
  std::vector<int> start;  ///< k-opt start (one location per agent); empty = the greedy placement
  std::size_t max_ties_listed = 64;  ///< exhaustive: how many tied optima to keep in `ties`

  /// Field paths `solver.k` (>= 1), `solver.start[i]` (a location index >= 0),
  /// `solver.max_ties_listed` (>= 1). The start's length and range are checked against the
  /// problem by Solve().
  Validation Validate() const;
};

struct PlacementResult : SolveSummary {
  std::vector<int> assignment;  ///< location index of each agent
  double cost = 0.0;            ///< the minimised cost (PlacementEvaluator::Cost)
  double value = 0.0;           ///< the objective's own value (Fisher information, P_m, penalty)
  /// Exhaustive only: placements tied with the optimum (`assignment` is one of them), the first
  /// SolverOptions::max_ties_listed in lexicographic order; `tie_count` counts all of them.
  std::vector<std::vector<int>> ties;
  std::uint64_t tie_count = 0;
};

/// Validates the problem and the options, builds the evaluator and runs the chosen solver.
/// Status: kOptimal (exhaustive, complete; stats.proven_bound = the optimal cost), kFeasible
/// (greedy, k-opt), kStopped (best so far: for the exhaustive search at least its greedy first
/// bound), kInvalid. `progress` gets the placements
/// evaluated, every 4096 of them.
PlacementResult Solve(const PlacementProblem& problem, const SolverOptions& options,
                      const StopCondition& stop = {}, const ProgressFn& progress = {});

/// The same on a prebuilt evaluator of a valid problem (the Monte Carlo study shares one model
/// across solves); the options are validated.
PlacementResult Solve(const PlacementEvaluator& ev, const SolverOptions& options,
                      const StopCondition& stop = {}, const ProgressFn& progress = {});

}  // namespace vigil::placement
