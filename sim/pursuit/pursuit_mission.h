#pragma once
/// \file
/// The pursuit mission of seed Algorithm 3.5, built from four transport-agnostic components with
/// message-shaped interfaces (what a DDS process would publish and subscribe):
///  - PursuitWorld: intruder ground truth and the stationary agents' detection logs; answers
///    queries (QueryAnswer) and reports IntruderEvents;
///  - PursuitTeam: the mobile agents' kinematics (3.37)-(3.41): takes a TeamAction (commands),
///    flies/loiters to the next arrival, reports who arrived and who loiters;
///  - PursuitCoordinator: the central authority (knowledge from queries only) and the planner:
///    knowledge snapshot in, TeamAction out;
///  - RunPursuitMission: the lock-step loop that wires them in one process.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/pursuit/central_authority.h"
#include "core/pursuit/intruder_truth.h"
#include "core/pursuit/planner.h"
#include "core/pursuit/pursuit_problem.h"

namespace vigil::sim {

struct PursuitMissionConfig {
  pursuit::PlannerKind planner = pursuit::PlannerKind::kAction;
  std::uint64_t seed = 1;
  std::uint64_t planner_work_limit = 0;  ///< work units per decision (0 = none); deterministic
  double planner_seconds = 0.0;          ///< wall-clock budget per decision (0 = none)
  bool keep_trace = false;               ///< keep every decision and intruder event
  int max_decisions = 1000000;           ///< guard against degenerate inputs (tiny flights)
  /// When set, called after every decision with what the authority knew and what the planner
  /// answered: for probes that re-plan the same request another way (tests/pursuit).
  std::function<void(const pursuit::PlanRequest&, const pursuit::PlanResult&)> on_decision;
};

/// One decision of the central authority.
struct PursuitDecision {
  double time = 0.0;
  pursuit::TeamAction action;
  double seconds = 0.0;
  SolveStatus status = SolveStatus::kFailed;
  std::size_t intruder_paths = 0;
  pursuit::Detection known;
};

struct PursuitMetrics {
  int intruders = 0, captured = 0, lost = 0;
  double capture_index = 0.0;  ///< (captured - lost) / intruders
  double missed_deadline_integral =
      0;                              ///< sum over stationary agents of the overdue-slack integral
  std::vector<double> idleness_mean;  ///< per stationary agent: time-average time since last visit
  std::vector<double> idleness_max;   ///< per stationary agent: longest time since a visit
  double fuel_used = 0.0;             ///< sum over agents (0 when fuel is ignored)
  double airborne_time = 0.0;         ///< sum over agents of time in flight or loitering
  int decisions = 0;
  double planner_seconds_median = 0, planner_seconds_p95 = 0, planner_seconds_max = 0;
  int planner_stopped = 0;  ///< decisions cut by the stop condition
};

struct PursuitMissionResult {
  PursuitMetrics metrics;
  std::vector<PursuitDecision> decisions;      ///< when keep_trace
  std::vector<pursuit::IntruderEvent> events;  ///< when keep_trace
};

/// Ground truth: intruders and the stationary agents' sensors.
class PursuitWorld {
 public:
  PursuitWorld(const pursuit::PursuitProblem& problem, std::uint64_t seed)
      : truth_(problem.roads, problem.intruder, seed) {}
  std::vector<pursuit::IntruderEvent> Advance(double t, const std::vector<int>& loitered) {
    return truth_.AdvanceTo(t, loitered);
  }
  pursuit::QueryAnswer Query(int node, double t) const {
    return {node, t, truth_.LatestDetection(node)};
  }
  const pursuit::IntruderTruth& truth() const { return truth_; }

 private:
  pursuit::IntruderTruth truth_;
};

/// The mobile agents: kinematics and the bookkeeping behind the metrics.
class PursuitTeam {
 public:
  explicit PursuitTeam(const pursuit::PursuitProblem& problem);
  const pursuit::TeamState& state() const { return state_; }
  /// Applies the commands and advances to the next arrival, or to `t_stop` if earlier (the step
  /// is then cut: metrics integrate up to it). Returns the nodes loitered during the step.
  std::vector<int> Step(const pursuit::TeamAction& action, double t_stop);
  /// Agents that reached their destination (or ended a loiter) at the current time, by node.
  std::vector<int> ArrivedNodes() const;
  void FillMetrics(PursuitMetrics* m) const;

 private:
  const pursuit::PursuitProblem& problem_;
  pursuit::TeamState state_;
  std::vector<double> idle_integral_, idle_max_;
  double overdue_ = 0.0, fuel_ = 0.0, airborne_ = 0.0;
};

/// The central authority: knowledge from queries, and the planner (one pursuit::Planner, whose
/// buffers every decision reuses).
class PursuitCoordinator {
 public:
  PursuitCoordinator(const pursuit::PursuitProblem& problem, const PursuitMissionConfig& config);
  pursuit::PlanResult Decide(const pursuit::TeamState& state);
  void Learn(const std::vector<pursuit::QueryAnswer>& answers, double now) {
    authority_.Update(answers, now);
  }
  void Captured(int node, double time) { authority_.OnCapture(node, time); }
  const pursuit::CentralAuthority& authority() const { return authority_; }
  int decisions() const { return decisions_; }
  /// From now on, every decision keeps the summary of the path set it generated with the `k`
  /// most probable paths (0: none, the default). The plans do not change.
  void KeepBelief(std::size_t k) { belief_paths_ = k; }
  /// The summary of the latest decision's path set (`generated` false before the first decision
  /// and after one made with no detection known).
  const pursuit::PathSummary& belief() const { return belief_; }
  /// The time of the latest decision (-1 before the first).
  double belief_time() const { return belief_time_; }

 private:
  const pursuit::PursuitProblem& problem_;
  PursuitMissionConfig config_;
  pursuit::CentralAuthority authority_;
  pursuit::Planner planner_;  ///< its buffers serve every decision of the mission
  int decisions_ = 0;
  std::size_t belief_paths_ = 0;
  pursuit::PathSummary belief_;
  double belief_time_ = -1.0;
};

/// Algorithm 3.5 in one process.
PursuitMissionResult RunPursuitMission(const pursuit::PursuitProblem& problem,
                                       const PursuitMissionConfig& config);

}  // namespace vigil::sim
