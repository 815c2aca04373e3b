#pragma once
/// \file
/// `localSearch` (seed Algorithm 3.8), the baseline: search_init random feasible action sequences
/// reaching t_search, each improved by moving to the best sequence of its k-neighbourhood (k = 2:
/// every sequence that differs in at most two route entries) until the best neighbour is the
/// sequence itself (search_iter = 0) or search_iter iterations.
///
/// A sequence is one route (list of destinations) per agent, replayed by the event dynamics; an
/// agent whose route runs out loiters. A neighbour that puts two agents on one stationary agent
/// is infeasible.

#include "core/pursuit/planner.h"

namespace vigil::pursuit {

/// The planner behind pursuit::Solve with PlannerKind::kLocal (callers use Solve, which
/// validates). `problem` and `request` must be valid; the random sequences come from `seed`.
/// `workspace` (may be null: a fresh one) holds the replay's buffers; the plan does not depend
/// on what it held before.
PlanResult LocalSearch(const PursuitProblem& problem, const PlanRequest& request,
                       std::uint64_t seed, const StopCondition& stop,
                       PlannerWorkspace* workspace = nullptr);

}  // namespace vigil::pursuit
