#include "core/pursuit/mobile_agents_action.h"

#include <algorithm>
#include <chrono>
#include <limits>

namespace vigil::pursuit {

namespace {

struct Child {
  StepOutcome out;
  TeamAction action;
  double cost;  // cost of the sequence up to and including this step
};

struct Frame {
  std::vector<Child> children;
  std::size_t next = 0;
};

constexpr std::size_t kMaxDepth = 100000;  // memory guard for absurd horizons

}  // namespace

PlanResult MobileAgentsAction(const PursuitProblem& problem, const PlanRequest& request,
                              const StopCondition& stop) {
  const auto start = std::chrono::steady_clock::now();
  PlanResult r;
  const InterceptionModel interception =
      BuildInterception(problem, request, stop, &r.intruder_paths, &r.belief);
  const double t_end = request.state.time + problem.search_depth;
  const double inf = std::numeric_limits<double>::infinity();

  auto expand = [&](const TeamState& state, double cost_so_far) {
    Frame f;
    for (auto& action : TeamActions(problem, state)) {
      StepOutcome out = ApplyStep(problem, state, action, interception, t_end);
      ++r.stats.nodes_expanded;
      if (!out.feasible) {
        ++r.stats.nodes_pruned;
        continue;
      }
      const double c = cost_so_far + out.cost;
      f.children.push_back({std::move(out), std::move(action), c});
    }
    std::sort(f.children.begin(), f.children.end(), [](const Child& a, const Child& b) {
      return a.cost != b.cost ? a.cost < b.cost : a.action < b.action;
    });
    stop.Charge(f.children.size() + 1);
    return f;
  };

  double best = inf;
  TeamAction best_first;
  std::vector<TeamAction> best_plan;
  double best_end = 0.0;
  // The deepest partial sequence (greedy dive): the answer when stopped before any complete one.
  double deep_time = -inf;
  std::vector<TeamAction> deep_plan;
  double deep_cost = 0.0;

  std::vector<Frame> stack;
  std::vector<TeamAction> seq;
  stack.push_back(expand(request.state, 0.0));
  bool stopped = false;
  std::string why;
  while (!stack.empty()) {
    Frame& f = stack.back();
    if (f.next == f.children.size()) {
      stack.pop_back();
      if (!seq.empty()) seq.pop_back();
      continue;
    }
    Child& c = f.children[f.next++];
    if (!best_first.empty() && c.cost > best + 1e-9 * std::max(1.0, best)) {
      // Children are sorted by cost: every remaining sibling is pruned by the bound too.
      r.stats.nodes_pruned += f.children.size() - f.next + 1;
      f.next = f.children.size();
      continue;
    }
    const TeamAction& first = seq.empty() ? c.action : seq.front();
    if (c.out.next.time >= t_end - kTimeEps) {
      if (BetterPlan(problem, request.state, c.cost, first, best, best_first)) {
        best = c.cost;
        best_first = first;
        best_plan = seq;
        best_plan.push_back(c.action);
        best_end = c.out.next.time;
      }
      continue;
    }
    if (c.out.next.time > deep_time) {
      deep_time = c.out.next.time;
      deep_plan = seq;
      deep_plan.push_back(c.action);
      deep_cost = c.cost;
    }
    if (stop.ShouldStop()) {
      stopped = true;
      why = "stop condition fired";
      break;
    }
    if (stack.size() >= kMaxDepth) {
      stopped = true;
      why = "search depth guard reached";
      break;
    }
    seq.push_back(c.action);
    TeamState next_state = c.out.next;  // `c` dies when the stack grows
    const double next_cost = c.cost;
    stack.push_back(expand(next_state, next_cost));
  }

  if (!best_first.empty()) {
    r.action = best_first;
    r.plan = std::move(best_plan);
    r.cost = best;
    r.plan_end = best_end;
  } else if (!deep_plan.empty()) {
    r.action = deep_plan.front();
    r.plan = std::move(deep_plan);
    r.cost = deep_cost;
    r.plan_end = deep_time;
  }
  if (r.action.empty()) {
    // No feasible action at all (fuel): idle agents loiter, agents in flight keep going.
    r.action.assign(request.state.agents.size(), kKeep);
    for (int j = 0; j < static_cast<int>(r.action.size()); ++j) {
      if (IsIdle(request.state, j))
        r.action[static_cast<std::size_t>(j)] =
            request.state.agents[static_cast<std::size_t>(j)].node;
    }
    r.status = stopped ? SolveStatus::kStopped : SolveStatus::kInfeasible;
    r.message =
        stopped ? why + " before any action was evaluated" : "no feasible team action (fuel)";
  } else if (stopped) {
    r.status = SolveStatus::kStopped;
    r.message = why + (best_first.empty() ? "; deepest partial sequence returned"
                                          : "; best complete sequence so far");
  } else {
    r.status = SolveStatus::kOptimal;
    r.message = "exhaustive search over t_search completed";
    r.stats.proven_bound = r.cost;
  }
  r.stats.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace vigil::pursuit
