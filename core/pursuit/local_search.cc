#include "core/pursuit/local_search.h"

#include <algorithm>
#include <chrono>
#include <limits>

#include "core/common/rng.h"
#include "core/pursuit/planner_workspace.h"

namespace vigil::pursuit {

namespace {

using Routes = std::vector<std::vector<int>>;

struct Evaluation {
  bool feasible = false;
  double cost = std::numeric_limits<double>::infinity();
  TeamAction first;        // the plan's first team action
  std::vector<int> steps;  // the plan, one team action of agent_count() entries after another
  std::vector<std::size_t> used;  // route entries consumed per agent
  double end = 0.0;
};

class Evaluator {
 public:
  Evaluator(const PursuitProblem& p, const TeamState& root, const InterceptionModel& im,
            PlannerWorkspace& ws)
      : p_(p), root_(root), im_(im), ws_(ws), t_end_(root.time + p.search_depth) {}

  /// Replays `routes`; when `rng` is given, idle agents with an exhausted route draw a random
  /// feasible team action instead (and the draw is appended to the routes).
  Evaluation Run(Routes& routes, Rng* rng) {
    Evaluation e;
    // The state after each step lives in ws_.step[0] and [1] in turn (never the step's input).
    const TeamState* s = &root_;
    int out = 0;
    const int m = p_.agent_count();
    std::vector<std::size_t>& idx = idx_;
    idx.assign(static_cast<std::size_t>(m), 0);
    e.steps.reserve(steps_hint_);
    std::vector<char>& taken = taken_;
    TeamAction& action = ws_.action;
    double cost = 0.0;
    while (s->time < t_end_ - kTimeEps) {
      action.assign(static_cast<std::size_t>(m), kKeep);
      if (rng != nullptr) {
        const std::size_t count = TeamActionsInto(p_, *s, ws_.actions);
        if (count == 0) return e;
        action =
            ws_.actions[static_cast<std::size_t>(Uniform01(*rng) * static_cast<double>(count))];
        for (int j = 0; j < m; ++j) {
          if (action[static_cast<std::size_t>(j)] != kKeep)
            routes[static_cast<std::size_t>(j)].push_back(action[static_cast<std::size_t>(j)]);
        }
      } else {
        taken.assign(static_cast<std::size_t>(p_.roads.node_count()), 0);
        for (int j = 0; j < m; ++j) {
          if (!IsIdle(*s, j))
            taken[static_cast<std::size_t>(s->agents[static_cast<std::size_t>(j)].node)] = 1;
        }
        for (int j = 0; j < m; ++j) {
          if (!IsIdle(*s, j)) continue;
          const auto& route = routes[static_cast<std::size_t>(j)];
          auto& k = idx[static_cast<std::size_t>(j)];
          const int dest =
              k < route.size() ? route[k++] : s->agents[static_cast<std::size_t>(j)].node;
          action[static_cast<std::size_t>(j)] = dest;
        }
        for (int j = 0; j < m; ++j) {
          const int dest = action[static_cast<std::size_t>(j)];
          if (dest == kKeep || dest == p_.roads.base()) continue;
          if (taken[static_cast<std::size_t>(dest)])
            return e;  // two agents on one stationary agent
          taken[static_cast<std::size_t>(dest)] = 1;
        }
        for (int j = 0; j < m; ++j) {
          if (action[static_cast<std::size_t>(j)] == p_.roads.base() && !p_.FuelModelled() &&
              s->agents[static_cast<std::size_t>(j)].node != p_.roads.base()) {
            return e;
          }
        }
      }
      StepOutcome& step = ws_.step[out];
      ApplyStepInto(p_, *s, action, im_, t_end_, step, &ws_.memo);
      if (!step.feasible) return e;
      cost += step.cost;
      if (e.steps.empty()) e.first = action;
      e.steps.insert(e.steps.end(), action.begin(), action.end());
      s = &step.next;
      out ^= 1;
    }
    steps_hint_ = std::max(steps_hint_, e.steps.size());
    e.feasible = true;
    e.cost = cost;
    e.end = s->time;
    e.used = rng != nullptr ? std::vector<std::size_t>() : idx;
    if (rng != nullptr) {
      for (const auto& route : routes) e.used.push_back(route.size());
    }
    return e;
  }

 private:
  const PursuitProblem& p_;
  const TeamState& root_;
  const InterceptionModel& im_;
  PlannerWorkspace& ws_;
  std::vector<char> taken_;
  std::vector<std::size_t> idx_;
  std::size_t steps_hint_ = 0;  // the longest plan so far: its size is reserved for the next
  double t_end_;
};

bool Better(const PursuitProblem& p, const TeamState& root, const Evaluation& a,
            const Evaluation& b) {
  if (!a.feasible) return false;
  if (!b.feasible) return true;
  return BetterPlan(p, root, a.cost, a.first, b.cost, b.first);
}

}  // namespace

PlanResult LocalSearch(const PursuitProblem& problem, const PlanRequest& request,
                       std::uint64_t seed, const StopCondition& stop, PlannerWorkspace* workspace) {
  const auto start = std::chrono::steady_clock::now();
  PlannerWorkspace local;
  PlannerWorkspace& ws = workspace != nullptr ? *workspace : local;
  PlanResult r;
  const InterceptionModel interception =
      BuildInterception(problem, request, stop, &r.intruder_paths, &r.belief);
  ws.memo.Reset(&interception);
  Evaluator eval(problem, request.state, interception, ws);
  Rng rng = MakeRng(seed, 0x10ca15ea4c4ULL);
  std::vector<int> options;
  options.reserve(static_cast<std::size_t>(problem.stationary_count()) + 1);
  for (int i = 0; i < problem.stationary_count(); ++i) options.push_back(i);
  if (problem.FuelModelled()) options.push_back(problem.roads.base());

  Evaluation best;
  bool stopped = false;
  // Best of the k = 2 neighbourhood of `routes` (Hamming distance <= 2 over used entries).
  auto neighbourhood = [&](const Routes& routes, const Evaluation& current, Routes* best_routes) {
    Evaluation winner = current;
    std::vector<std::pair<std::size_t, std::size_t>> entries;
    for (std::size_t j = 0; j < routes.size(); ++j) {
      for (std::size_t k = 0; k < current.used[j]; ++k) entries.emplace_back(j, k);
    }
    Routes work = routes;
    auto consider = [&]() {
      ++r.stats.nodes_expanded;
      Evaluation e = eval.Run(work, nullptr);
      if (!e.feasible) ++r.stats.nodes_pruned;
      if (Better(problem, request.state, e, winner)) {
        winner = std::move(e);
        *best_routes = work;
      }
      return stop.Charge();
    };
    for (std::size_t a = 0; a < entries.size() && !stopped; ++a) {
      auto& ea = work[entries[a].first][entries[a].second];
      const int orig_a = ea;
      for (int oa : options) {
        if (oa == orig_a) continue;
        ea = oa;
        if (consider()) stopped = true;
        if (stopped) break;
        for (std::size_t b = a + 1; b < entries.size() && !stopped; ++b) {
          auto& eb = work[entries[b].first][entries[b].second];
          const int orig_b = eb;
          for (int ob : options) {
            if (ob == orig_b) continue;
            eb = ob;
            if (consider()) {
              stopped = true;
              break;
            }
          }
          eb = orig_b;
        }
      }
      ea = orig_a;
    }
    return winner;
  };

  for (int init = 0; init < problem.local_search_init && !stopped; ++init) {
    Routes routes(static_cast<std::size_t>(problem.agent_count()));
    Evaluation kappa = eval.Run(routes, &rng);
    ++r.stats.nodes_expanded;
    if (!kappa.feasible) continue;
    if (Better(problem, request.state, kappa, best)) best = kappa;
    for (int iter = 0;
         !stopped && (problem.local_search_iter == 0 || iter < problem.local_search_iter); ++iter) {
      Routes next_routes = routes;
      Evaluation kappa2 = neighbourhood(routes, kappa, &next_routes);
      if (!Better(problem, request.state, kappa2, kappa))
        break;  // converged: the best neighbour is kappa itself
      kappa = std::move(kappa2);
      routes = std::move(next_routes);
      if (Better(problem, request.state, kappa, best)) best = kappa;
    }
  }

  ws.memo.Reset(nullptr);
  if (best.feasible) {
    r.action = best.first;
    const auto m = static_cast<std::size_t>(problem.agent_count());
    for (std::size_t k = 0; k < best.steps.size(); k += m)
      r.plan.emplace_back(best.steps.begin() + static_cast<std::ptrdiff_t>(k),
                          best.steps.begin() + static_cast<std::ptrdiff_t>(k + m));
    r.cost = best.cost;
    r.plan_end = best.end;
    r.status = stopped ? SolveStatus::kStopped : SolveStatus::kFeasible;
    r.message = stopped ? "stop condition fired; best sequence so far" : "local search converged";
  } else {
    r.action.assign(request.state.agents.size(), kKeep);
    for (int j = 0; j < static_cast<int>(r.action.size()); ++j) {
      if (IsIdle(request.state, j))
        r.action[static_cast<std::size_t>(j)] =
            request.state.agents[static_cast<std::size_t>(j)].node;
    }
    r.status = stopped ? SolveStatus::kStopped : SolveStatus::kFailed;
    r.message = "no feasible random sequence found";
  }
  r.stats.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace vigil::pursuit
