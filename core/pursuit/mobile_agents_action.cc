#include "core/pursuit/mobile_agents_action.h"

#include <algorithm>
#include <chrono>
#include <limits>

#include "core/pursuit/planner_workspace.h"

namespace vigil::pursuit {

namespace {

constexpr std::size_t kMaxDepth = 100000;  // memory guard for absurd horizons

}  // namespace

PlanResult MobileAgentsAction(const PursuitProblem& problem, const PlanRequest& request,
                              const StopCondition& stop, PlannerWorkspace* workspace) {
  const auto start = std::chrono::steady_clock::now();
  PlannerWorkspace local;
  PlannerWorkspace& ws = workspace != nullptr ? *workspace : local;
  PlanResult r;
  const InterceptionModel interception =
      BuildInterception(problem, request, stop, &r.intruder_paths, &r.belief);
  ws.memo.Reset(&interception);
  const double t_end = request.state.time + problem.search_depth;
  const double inf = std::numeric_limits<double>::infinity();

  // Fills frame `depth` with the feasible children of `state`, in visiting order.
  auto expand = [&](std::size_t depth, const TeamState& state, double cost_so_far) {
    ActionFrame& f = ws.Frame(depth);
    const std::size_t count = TeamActionsInto(problem, state, f.actions);
    if (f.children.size() < count) f.children.resize(count);
    f.kept = 0;
    f.next = 0;
    for (std::size_t a = 0; a < count; ++a) {
      ActionChild& c = f.children[f.kept];
      ApplyStepInto(problem, state, f.actions[a], interception, t_end, c.out, &ws.memo);
      ++r.stats.nodes_expanded;
      if (!c.out.feasible) {
        ++r.stats.nodes_pruned;
        continue;
      }
      c.action = a;
      c.cost = cost_so_far + c.out.cost;
      ++f.kept;
    }
    f.order.resize(f.kept);
    for (std::size_t k = 0; k < f.kept; ++k) f.order[k] = static_cast<std::uint32_t>(k);
    // (cost, action) is a strict order (the actions differ), so the visiting order is unique.
    std::sort(f.order.begin(), f.order.end(), [&f](std::uint32_t x, std::uint32_t y) {
      const ActionChild& a = f.children[x];
      const ActionChild& b = f.children[y];
      return a.cost != b.cost ? a.cost < b.cost : f.actions[a.action] < f.actions[b.action];
    });
    stop.Charge(f.kept + 1);
  };

  double best = inf;
  TeamAction best_first;
  std::vector<TeamAction> best_plan;
  double best_end = 0.0;
  // The deepest partial sequence (greedy dive): the answer when stopped before any complete one.
  double deep_time = -inf;
  std::vector<TeamAction> deep_plan;
  double deep_cost = 0.0;

  // seq[d] = the action taken at depth d on the current branch (it lives in frame d).
  std::vector<const TeamAction*> seq;
  auto sequence = [&seq](const TeamAction& last) {
    std::vector<TeamAction> plan;
    plan.reserve(seq.size() + 1);
    for (const TeamAction* a : seq) plan.push_back(*a);
    plan.push_back(last);
    return plan;
  };
  std::size_t depth = 0;  // frames [0, depth] are live
  expand(0, request.state, 0.0);
  bool stopped = false;
  std::string why;
  for (;;) {
    ActionFrame& f = ws.Frame(depth);
    if (f.next == f.kept) {
      if (depth == 0) break;
      --depth;
      seq.pop_back();
      continue;
    }
    const ActionChild& c = f.children[f.order[f.next++]];
    const TeamAction& action = f.actions[c.action];
    if (!best_first.empty() && c.cost > best + 1e-9 * std::max(1.0, best)) {
      // Children are sorted by cost: every remaining sibling is pruned by the bound too.
      r.stats.nodes_pruned += f.kept - f.next + 1;
      f.next = f.kept;
      continue;
    }
    const TeamAction& first = seq.empty() ? action : *seq.front();
    if (c.out.next.time >= t_end - kTimeEps) {
      if (BetterPlan(problem, request.state, c.cost, first, best, best_first)) {
        best = c.cost;
        best_first = first;
        best_plan = sequence(action);
        best_end = c.out.next.time;
      }
      continue;
    }
    if (c.out.next.time > deep_time) {
      deep_time = c.out.next.time;
      deep_plan = sequence(action);
      deep_cost = c.cost;
    }
    if (stop.ShouldStop()) {
      stopped = true;
      why = "stop condition fired";
      break;
    }
    if (depth + 1 >= kMaxDepth) {
      stopped = true;
      why = "search depth guard reached";
      break;
    }
    seq.push_back(&action);
    ++depth;
    expand(depth, c.out.next, c.cost);  // frame `depth - 1`, holding `c`, is left as it is
  }
  ws.memo.Reset(nullptr);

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
