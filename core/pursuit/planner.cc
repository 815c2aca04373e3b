#include "core/pursuit/planner.h"

#include <algorithm>
#include <cmath>

#include "core/pursuit/local_search.h"
#include "core/pursuit/mobile_agents_action.h"

namespace vigil::pursuit {

std::unique_ptr<PursuitPlanner> MakePlanner(PlannerKind kind) {
  if (kind == PlannerKind::kLocal) return std::make_unique<LocalSearch>();
  return std::make_unique<MobileAgentsAction>();
}

const char* PlannerName(PlannerKind kind) {
  return kind == PlannerKind::kLocal ? "local" : "action";
}

InterceptionModel BuildInterception(const PursuitProblem& problem, const PlanRequest& request,
                                    const StopCondition& stop, std::size_t* path_count) {
  if (request.latest.node < 0) {
    if (path_count) *path_count = 0;
    return {};
  }
  const double t_f = request.state.time + problem.search_depth + problem.LongestLeg();
  const PathSet paths = GeneratePaths(problem.roads, problem.intruder, request.latest,
                                      request.empty_queries, t_f, problem.paths, stop);
  if (path_count) *path_count = paths.paths.size();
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
