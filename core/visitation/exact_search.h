#pragma once
/// \file
/// Exact feasibility of persistent visitation (seed §3.1.3-3.1.4): is there an infinite visit
/// sequence from x(0) = r that never misses a deadline? Answers with a feasible cycle (a closed
/// walk from the start object whose infinite repetition meets every deadline, with its margin)
/// or a proof that none exists.
///
/// Method: depth-first search over post-visit states (p, x) - the states of the verifier
/// automaton of Algorithm 3.1, mended (see docs/seed-notes.md and docs/visitation.md):
///  - monotonicity: if x' >= x componentwise at the same position, every sequence feasible from
///    x is feasible from x' (resets are fixed values, decrements are equal);
///  - success: a state x' at the position of a state x on the current path with x' >= x closes a
///    cycle: repeating the segment between them stays feasible forever (each pass starts with at
///    least the slack of the previous one, and the segment visits every object, so the second
///    pass is exactly periodic);
///  - dead states: a state whose subtree holds no infinite path is recorded, generalised to the
///    greatest slack vector its children's reasons for dying allow (docs/visitation.md); any
///    later state that vector dominates is dead too (dominance pruning). The state graph is finite
///    (a state is a function of the last max_i r_i / min T_ij steps), so the search ends, and if it
///    ends without a cycle no infinite feasible sequence exists (König's lemma);
///  - a state where some object cannot be reached directly before its slack runs out is dead
///    (the travel times are Euclidean, so no detour is faster), and so is one where neither order
///    of some pair, or no walk through the k objects of least slack (a lower bound on its length:
///    the least travel time into each of them), meets their slack (docs/visitation.md).

#include <cstdint>

#include "core/common/solve_status.h"
#include "core/common/stop_condition.h"
#include "core/visitation/visitation_problem.h"
#include "core/visitation/visitation_result.h"

namespace vigil::visitation {

/// `progress` is called with the states expanded so far every kExactProgressEvery states (long
/// proofs of infeasibility take millions).
inline constexpr std::uint64_t kExactProgressEvery = 4096;

/// The exact search (the building block of visitation::Solve, visitation_solver.h, which callers
/// use). kOptimal with `regime` = {transient 0, the cycle from the start object} and `margin` = its
/// least slack in the periodic regime; `steps` = one pass of the cycle from x(0). kInfeasible
/// when the search is exhausted; kStopped when `stop` fired. stats: states expanded, pruned.
VisitationResult SolveExact(const VisitationProblem& problem, const StopCondition& stop,
                            const ProgressFn& progress = {});

}  // namespace vigil::visitation
