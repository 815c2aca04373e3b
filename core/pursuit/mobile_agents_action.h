#pragma once
/// \file
/// `mobileAgentsAction` (seed Algorithm 3.7): exhaustive search over the team's action sequences
/// within t_search, pruned by the cost bound (a partial sequence whose cost already exceeds the
/// best complete one is dropped; valid because every step cost (3.52) is >= 0 once
/// P_capture <= 1).
///
/// Departures (docs/seed-notes.md §3.3): agents in flight keep their destination (the printed
/// line 12 empties Z when agent 1 is in flight); the search is depth-first with children visited
/// in increasing step cost, so the bound tightens early; ties between first actions are broken
/// lexicographically (BetterPlan).

#include "core/pursuit/planner.h"

namespace vigil::pursuit {

/// The planner behind pursuit::Solve with PlannerKind::kAction (callers use Solve, which
/// validates). `problem` and `request` must be valid. `workspace` (may be null: a fresh one)
/// holds the search's buffers; the plan does not depend on what it held before.
PlanResult MobileAgentsAction(const PursuitProblem& problem, const PlanRequest& request,
                              const StopCondition& stop, PlannerWorkspace* workspace = nullptr);

}  // namespace vigil::pursuit
