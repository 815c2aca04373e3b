#include "core/pursuit/planner.h"

#include <algorithm>
#include <cmath>

#include "core/pursuit/local_search.h"
#include "core/pursuit/mobile_agents_action.h"
#include "core/pursuit/planner_workspace.h"

namespace vigil::pursuit {

Validation PlanProblem::Validate() const {
  if (auto e = problem.Validate()) return e;
  const TeamState& s = request.state;
  if (static_cast<int>(s.agents.size()) != problem.agent_count()) {
    return FieldError{"request.state.agents",
                      "one state per mobile agent (" + std::to_string(problem.agent_count()) + ")",
                      std::to_string(s.agents.size())};
  }
  if (static_cast<int>(s.slack.size()) != problem.stationary_count()) {
    return FieldError{
        "request.state.slack",
        "one slack per stationary agent (" + std::to_string(problem.stationary_count()) + ")",
        std::to_string(s.slack.size())};
  }
  const int nodes = problem.roads.node_count();
  for (std::size_t j = 0; j < s.agents.size(); ++j) {
    if (s.agents[j].node < 0 || s.agents[j].node >= nodes) {
      return FieldError{FieldPath("request.state.agents", j, "node"),
                        "a node index in [0, " + std::to_string(nodes) + ")",
                        std::to_string(s.agents[j].node)};
    }
  }
  if (request.latest.node >= nodes) {
    return FieldError{"request.latest.node", "a node index < " + std::to_string(nodes) + " or -1",
                      std::to_string(request.latest.node)};
  }
  for (std::size_t q = 0; q < request.empty_queries.size(); ++q) {
    const int node = request.empty_queries[q].node;
    if (node < 0 || node >= nodes) {
      return FieldError{FieldPath("request.empty_queries", q, "node"),
                        "a node index in [0, " + std::to_string(nodes) + ")", std::to_string(node)};
    }
  }
  return std::nullopt;
}

Validation PlanOptions::Validate() const {
  if (planner != PlannerKind::kAction && planner != PlannerKind::kLocal) {
    return FieldError{"pursuit.planner", "\"action\" or \"local\"",
                      std::to_string(static_cast<int>(planner))};
  }
  return std::nullopt;
}

Planner::Planner() : workspace_(std::make_unique<PlannerWorkspace>()) {}
Planner::~Planner() = default;
Planner::Planner(Planner&&) noexcept = default;
Planner& Planner::operator=(Planner&&) noexcept = default;

PlanResult Planner::Solve(const PlanProblem& problem, const PlanOptions& options,
                          const StopCondition& stop, const ProgressFn& progress) {
  PlanResult r;
  if (r.RejectInvalid(problem.Validate()) || r.RejectInvalid(options.Validate())) return r;
  if (!workspace_) workspace_ = std::make_unique<PlannerWorkspace>();  // moved from
  r = options.planner == PlannerKind::kLocal
          ? LocalSearch(problem.problem, problem.request, options.seed, stop, workspace_.get())
          : MobileAgentsAction(problem.problem, problem.request, stop, workspace_.get());
  if (progress) progress({r.stats.nodes_expanded, r.stats.nodes_expanded});
  return r;
}

PlanResult Solve(const PlanProblem& problem, const PlanOptions& options, const StopCondition& stop,
                 const ProgressFn& progress) {
  Planner planner;
  return planner.Solve(problem, options, stop, progress);
}

const char* PlannerName(PlannerKind kind) {
  return kind == PlannerKind::kLocal ? "local" : "action";
}

InterceptionModel BuildInterception(const PursuitProblem& problem, const PlanRequest& request,
                                    const StopCondition& stop, std::size_t* path_count,
                                    PathSummary* belief) {
  if (request.latest.node < 0) {
    if (path_count) *path_count = 0;
    return {};
  }
  const double t_f = request.state.time + problem.search_depth + problem.LongestLeg();
  const PathSet paths = GeneratePaths(problem.roads, problem.intruder, request.latest,
                                      request.empty_queries, t_f, problem.paths, stop);
  if (path_count) *path_count = paths.paths.size();
  if (belief != nullptr && request.belief_paths > 0)
    *belief = SummarizePaths(paths, request.belief_paths, problem.roads.node_count());
  return InterceptionModel(paths, problem.intruder.speed(), problem.roads.node_count());
}

double FirstActionSlack(const PursuitProblem& problem, const TeamState& root,
                        const TeamAction& first) {
  const int base = problem.roads.base();
  const double base_slack = problem.deadlines.empty() ? 0.0
                                                      : *std::max_element(problem.deadlines.begin(),
                                                                          problem.deadlines.end());
  double sum = 0.0;
  for (std::size_t j = 0; j < first.size(); ++j) {
    const int dest = first[j];
    if (dest == kKeep || !IsIdle(root, static_cast<int>(j))) continue;
    sum += dest == base ? base_slack : root.slack[static_cast<std::size_t>(dest)];
  }
  return sum;
}

bool BetterPlan(const PursuitProblem& problem, const TeamState& root, double cost,
                const TeamAction& first, double best_cost, const TeamAction& best_first) {
  if (best_first.empty()) return true;
  const double tol = 1e-9 * std::max(1.0, std::abs(best_cost));
  if (cost < best_cost - tol) return true;
  if (cost > best_cost + tol) return false;
  const double a = FirstActionSlack(problem, root, first);
  const double b = FirstActionSlack(problem, root, best_first);
  if (a < b - 1e-9) return true;
  if (a > b + 1e-9) return false;
  return first < best_first;
}

}  // namespace vigil::pursuit
