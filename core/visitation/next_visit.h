#pragma once
/// \file
/// The one-decision API of persistent visitation: from an *arbitrary* state, which object should
/// an agent visit next? Every visitation heuristic of seed §3.1.5 (EDF 3.11, one-step 3.13/3.14,
/// two-step 3.16/3.17 and their k-step extensions) is this function; the single-agent simulator
/// and the multi-agent runtime both call it.
///
/// The state need not be the single-agent one of (3.5)-(3.9): the agent may stand at a base point
/// (not an object), slacks may come from a shared knowledge snapshot, and objects claimed by
/// teammates can be excluded. Usage:
///
///     NextVisitQuery q;
///     q.slack = x;                 // x_j now, one per object (time units)
///     q.deadlines = r;             // r_j
///     q.travel = T;                // T(i, j) = d_ij / v between objects
///     q.from_here = t;             // travel time from the agent's location to each object
///     q.current_object = -1;       // or the index of the object the agent is at
///     q.excluded = claimed;        // optional: objects a teammate will serve
///     NextVisitDecision d = DecideNextVisit(q, *ParseHeuristic("mm2"));
///     if (d.next) fly_to(*d.next);
///
/// Excluded objects are neither destinations of the lookahead nor counted in its score (their
/// slack is the teammate's business). Ties: scores within kScoreTieTolerance are equal and the
/// candidate whose first step has the lowest object index wins (see docs/seed-notes.md).

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/common/stop_condition.h"
#include "core/visitation/heuristic.h"

namespace vigil::visitation {

/// Scores closer than this are equal (then the lowest first-step index wins).
inline constexpr double kScoreTieTolerance = 1e-9;

struct NextVisitQuery {
  Eigen::VectorXd slack;      ///< x_j, one entry per object (may be negative after a failure).
  Eigen::VectorXd deadlines;  ///< r_j > 0, the value a visit resets x_j to.
  Eigen::MatrixXd travel;     ///< travel(i, j): time from object i to object j.
  /// Travel time from the agent's location to each object. Empty: use travel.row(current_object).
  Eigen::VectorXd from_here;
  int current_object = -1;     ///< Index of the object the agent is at (not a candidate), or -1.
  std::vector<bool> excluded;  ///< Optional mask (size n or empty): objects not to plan for.
};

struct NextVisitDecision {
  std::optional<int> next;   ///< Chosen object index; empty when no object is eligible.
  double score = 0.0;        ///< Score of the chosen first step (EDF: its slack).
  std::vector<int> path;     ///< Best lookahead path starting with `next` (EDF: {next}).
  std::uint64_t nodes = 0;   ///< Lookahead nodes (partial paths) evaluated.
  std::uint64_t pruned = 0;  ///< Subtrees cut by the branch-and-bound bound.
  bool stopped = false;      ///< The stop condition fired: best answer found so far.
};

/// Chooses the next object to visit under `heuristic` from the state in `query`.
/// Precondition: sizes agree (slack, deadlines, travel n x n, from_here n or empty, excluded n or
/// empty); violating it is a programming error and throws std::invalid_argument in every build
/// (VIGIL_CHECK, core/common/check.h). With `heuristic.prune` the k-step search
/// is branch and bound and returns exactly the decision full enumeration returns.
NextVisitDecision DecideNextVisit(const NextVisitQuery& query, const Heuristic& heuristic,
                                  const StopCondition& stop = StopCondition());

}  // namespace vigil::visitation
