#pragma once
/// \file
/// The one planner entry point of the pursuit problem (the solver shape of
/// core/common/solve_status.h): a knowledge snapshot in, the team's next action out. Both
/// `mobileAgentsAction` (Algorithm 3.7) and `localSearch` (Algorithm 3.8) sit behind it, chosen by
/// PlanOptions::planner, so the mission loop, the sweeps and the DDS planner process are
/// planner-agnostic.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/common/solve_status.h"
#include "core/common/stop_condition.h"
#include "core/pursuit/path_summary.h"
#include "core/pursuit/pursuit_problem.h"

namespace vigil::pursuit {

/// What the central authority knows when it decides (Algorithm 3.5, line 5-6): the team state,
/// the latest non-stale detection (node < 0: none) and the recent empty queries.
struct PlanRequest {
  TeamState state;
  Detection latest;
  std::vector<EmptyQuery> empty_queries;
  /// K > 0: the result carries the summary of the path set the planner generated
  /// (PlanResult::belief, SummarizePaths with K paths) for observers; 0: no summary. The plan
  /// itself never depends on it.
  std::size_t belief_paths = 0;
};

/// The problem of one decision: the pursuit problem and what the central authority knows now.
/// Both are borrowed for the duration of the call.
struct PlanProblem {
  const PursuitProblem& problem;
  const PlanRequest& request;

  /// problem.Validate(), then the request against it (field paths under `request.`): one agent
  /// state per mobile agent, one slack per stationary agent, detection and query nodes in range.
  Validation Validate() const;
};

struct PlanOptions {
  PlannerKind planner = PlannerKind::kAction;
  std::uint64_t seed =
      0;  ///< randomness of randomised planners (localSearch): same seed, same plan

  /// `pursuit.planner` must name a planner.
  Validation Validate() const;
};

struct PlanResult : SolveSummary {
  TeamAction action;               ///< first team action (kKeep for agents in flight)
  std::vector<TeamAction> plan;    ///< the whole minimal-cost sequence found
  double cost = 0.0;               ///< its cost (3.53)
  double plan_end = 0.0;           ///< tau at the end of the sequence
  std::size_t intruder_paths = 0;  ///< |S| used
  /// The path set's summary when request.belief_paths > 0 and a set was generated (a detection
  /// was known; `generated` says so).
  PathSummary belief;
};

class PlannerWorkspace;

/// A planner that keeps its working memory (search frames, step buffers, the capture memo)
/// from one decision to the next, so that a mission's decisions stop allocating once the buffers
/// have grown: hold one per mission loop (sim::PursuitCoordinator does). Plans are those of
/// pursuit::Solve, bit for bit: nothing a decision computes is reused by the next. Not
/// thread-safe: one Planner per thread.
class Planner {
 public:
  Planner();
  ~Planner();
  Planner(Planner&&) noexcept;
  Planner& operator=(Planner&&) noexcept;

  /// pursuit::Solve with this planner's buffers.
  PlanResult Solve(const PlanProblem& problem, const PlanOptions& options,
                   const StopCondition& stop = {}, const ProgressFn& progress = {});

 private:
  std::unique_ptr<PlannerWorkspace> workspace_;
};

/// Plans one decision with options.planner (a Planner of its own for the call). Returns an action
/// for every idle agent whatever the stop condition says: when it fires, the best plan found so far
/// (status kStopped). kOptimal (mobileAgentsAction completed: stats.proven_bound = the cost, the
/// least over every sequence within t_search), kFeasible (localSearch), kInfeasible / kFailed (no
/// feasible sequence; idle agents loiter), kInvalid (no action). `progress` is called once, at the
/// end, with the nodes expanded: a decision is short.
PlanResult Solve(const PlanProblem& problem, const PlanOptions& options,
                 const StopCondition& stop = {}, const ProgressFn& progress = {});

/// "action" (mobileAgentsAction) or "local" (localSearch).
const char* PlannerName(PlannerKind kind);

/// Paths (Algorithm 3.6) for a request, up to the end of the longest sequence the planners can
/// produce (tau + t_search + the longest leg), and the interception model built on them. With
/// `belief` and request.belief_paths > 0, also the set's SummarizePaths (left untouched when no
/// detection is known: no set is generated).
InterceptionModel BuildInterception(const PursuitProblem& problem, const PlanRequest& request,
                                    const StopCondition& stop, std::size_t* path_count,
                                    PathSummary* belief = nullptr);

/// Sum of the slack at `root` of the stationary agents the first action sends idle agents to (or
/// keeps them loitering at); the base counts as its largest deadline. Smaller = more urgent.
double FirstActionSlack(const PursuitProblem& problem, const TeamState& root,
                        const TeamAction& first);

/// Deterministic order of (cost, first action) at decision state `root`: lower cost first; costs
/// within a relative 1e-9 are ties, broken first by the more urgent first action (smaller
/// FirstActionSlack: earliest deadline first, the rule of Section 3.1's EDF), then by the
/// lexicographically smaller first action. Without the urgency rule, a search whose horizon is
/// shorter than a flight sees every action at the same cost and the lowest-index rule parks the
/// agents at the first stationary agents for the whole mission (docs/seed-notes.md, Alg. 3.7).
bool BetterPlan(const PursuitProblem& problem, const TeamState& root, double cost,
                const TeamAction& first, double best_cost, const TeamAction& best_first);

}  // namespace vigil::pursuit
