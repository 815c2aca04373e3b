#include "core/placement/solver.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

namespace vigil::placement {
namespace {

using Clock = std::chrono::steady_clock;

bool HasRepeat(const std::vector<int>& a) {
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = i + 1; j < a.size(); ++j)
      if (a[i] >= 0 && a[i] == a[j]) return true;
  return false;
}

/// Advances `a` (digits in [0, m), last digit fastest) to the next tuple; false after the last.
bool NextTuple(std::vector<int>& a, int m) {
  for (std::size_t i = a.size(); i-- > 0;) {
    if (++a[i] < m) return true;
    a[i] = 0;
  }
  return false;
}

void Finish(const PlacementEvaluator& ev, PlacementResult& r, Clock::time_point t0) {
  r.stats.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  if (!r.assignment.empty()) r.value = ev.ValueOfCost(r.cost);
}

}  // namespace

std::string SolverName(SolverKind s) {
  switch (s) {
    case SolverKind::kExhaustive:
      return "exhaustive";
    case SolverKind::kGreedy:
      return "greedy";
    case SolverKind::kKOpt:
      return "kopt";
  }
  return "?";
}

namespace {

/// Depth-first enumeration of every placement in lexicographic order (agent 0's location most
/// significant), with the incremental cost; candidates that may beat or tie the best are
/// re-evaluated exactly with Cost(), so rounding drift cannot decide a tie.
struct Exhaustive {
  const PlacementEvaluator& ev;
  const StopCondition& stop;
  const ProgressFn& progress;
  std::size_t max_ties;
  PlacementEvaluator::Incremental inc{ev};
  std::vector<int> a;
  std::vector<int> used;  // agents per location (no colocation)
  PlacementResult r;
  bool stopped = false;
  /// The cost of a real placement (a greedy one, found first): nothing costlier can be optimal,
  /// so the bound prunes before the lexicographic order reaches a good incumbent.
  double upper = std::numeric_limits<double>::infinity();

  /// What a placement must not exceed (beyond the margins) to be optimal or tied.
  double Best() const { return r.assignment.empty() ? upper : std::min(r.cost, upper); }

  void Visit(int j) {
    const int g = ev.num_agents(), m = ev.num_locations();
    const bool coloc = ev.problem().allow_colocation;
    for (int l = 0; l < m && !stopped; ++l) {
      if (!coloc && used[static_cast<std::size_t>(l)]) continue;
      a[static_cast<std::size_t>(j)] = l;
      // The cost with agent j at l, without an Add/Remove pair: most placements end here (the
      // last agent's, and every partial one the bound prunes).
      const double cost = inc.CostWith(j, l);
      if (j + 1 == g) {
        Leaf(cost);
        continue;
      }
      if (Hopeless(cost, j + 1)) {
        Skip(j + 1);
        continue;
      }
      inc.Add(j, l);
      ++used[static_cast<std::size_t>(l)];
      Visit(j + 1);
      --used[static_cast<std::size_t>(l)];
      inc.Remove(j, l);
    }
  }

  /// Every completion of a partial placement (agents [0, j) placed, incremental cost `cost`)
  /// would be pruned by Leaf(): its incremental cost is at least cost + Σ_{a >= j}
  /// MinMarginal(a) =: lb, and approx - best - 1e-9 max(1, |approx|) increases with approx, so
  /// lb > best + 1e-9 max(1, |lb|) prunes them all (twice that margin covers the rounding of the
  /// incremental sums).
  bool Hopeless(double cost, int j) const {
    const double best = Best();
    if (std::isinf(best)) return false;
    const double lb = cost + rest[static_cast<std::size_t>(j)];
    return lb > best + 2e-9 * std::max({1.0, std::abs(lb), std::abs(best)});
  }

  /// Counts the leaves below agents [0, j) as evaluated and pruned, without visiting them.
  void Skip(int j) {
    const int g = ev.num_agents(), m = ev.num_locations();
    const bool coloc = ev.problem().allow_colocation;
    std::uint64_t leaves = 1;
    for (int k = j; k < g; ++k) leaves *= static_cast<std::uint64_t>(coloc ? m : m - k);
    r.stats.nodes_expanded += leaves;
    r.stats.nodes_pruned += leaves;
    const std::uint64_t batches = (unbilled + leaves) / 256 - unbilled / 256;
    const std::uint64_t reports = (unbilled + leaves) / 4096 - unbilled / 4096;
    unbilled += leaves;
    if (batches > 0 && stop.Charge(256 * batches)) stopped = true;
    if (progress && reports > 0) progress({r.stats.nodes_expanded, 0});
  }

  /// The placement `a`, whose incremental cost is `approx`.
  void Leaf(double approx) {
    ++r.stats.nodes_expanded;
    const double slack = 1e-9 * std::max(1.0, std::abs(approx));
    if (approx > Best() + slack) {
      ++r.stats.nodes_pruned;
    } else {
      const double c = ev.Cost(a);
      if (r.assignment.empty() || (c < r.cost && !ev.Tied(c, r.cost))) {
        r.assignment = a;
        r.cost = c;
        info = ev.Information(a);
        r.ties.assign(1, a);
        r.tie_count = 1;
      } else if (ev.Tied(c, r.cost)) {
        ++r.tie_count;
        if (r.ties.size() < max_ties) r.ties.push_back(a);
        // Tie-break: more Fisher information, then the lexicographically first (found first).
        const double i = ev.Information(a);
        if (i > info && !ev.Tied(i, info)) r.assignment = a, r.cost = c, info = i;
      }
    }
    // Charging the shared stop condition costs atomics: charge in batches of 256 placements.
    if ((++unbilled & 255u) == 0 && stop.Charge(256)) stopped = true;
    if (progress && (unbilled & 4095u) == 0) progress({r.stats.nodes_expanded, 0});
  }
  std::uint64_t unbilled = 0;
  double info = 0.0;         // Fisher information of r.assignment
  std::vector<double> rest;  // rest[j] = Σ_{a >= j} MinMarginal(a): bound of agents j.. unplaced
};

/// The placement that puts each agent in turn where the incremental cost is lowest (g m steps,
/// against the search's (n + |E|)^g), with its exact cost: the exhaustive search's first bound,
/// and what a search stopped before it found better returns.
struct Bound {
  std::vector<int> assignment;
  double cost = std::numeric_limits<double>::infinity();
};

Bound GreedyBound(const PlacementEvaluator& ev) {
  const int g = ev.num_agents(), m = ev.num_locations();
  const bool coloc = ev.problem().allow_colocation;
  PlacementEvaluator::Incremental inc{ev};
  std::vector<int> a(static_cast<std::size_t>(g), -1);
  for (int j = 0; j < g; ++j) {
    int best = -1;
    double best_cost = 0.0;
    for (int l = 0; l < m; ++l) {
      if (!coloc && std::find(a.begin(), a.end(), l) != a.end()) continue;
      const double c = inc.CostWith(j, l);
      if (best < 0 || c < best_cost) best = l, best_cost = c;
    }
    if (best < 0) return {};
    a[static_cast<std::size_t>(j)] = best;
    inc.Add(j, best);
  }
  const double cost = ev.Cost(a);
  return {std::move(a), cost};
}

PlacementResult SolveExhaustive(const PlacementEvaluator& ev, const StopCondition& stop,
                                const ProgressFn& progress, std::size_t max_ties_listed) {
  const auto t0 = Clock::now();
  Exhaustive search{ev, stop, progress, std::max<std::size_t>(1, max_ties_listed)};
  search.a.assign(static_cast<std::size_t>(ev.num_agents()), -1);
  search.used.assign(static_cast<std::size_t>(ev.num_locations()), 0);
  search.rest.assign(static_cast<std::size_t>(ev.num_agents()) + 1, 0.0);
  for (int j = ev.num_agents(); j-- > 0;)
    search.rest[static_cast<std::size_t>(j)] =
        search.rest[static_cast<std::size_t>(j) + 1] + ev.MinMarginal(j);
  Bound greedy = GreedyBound(ev);
  search.upper = greedy.cost;
  // A condition that fired before the start stops at once (the search polls in batches).
  search.stopped = stop.ShouldStop();
  if (!search.stopped) search.Visit(0);
  PlacementResult r = std::move(search.r);
  if (search.stopped) {
    // The bound pruned what costs more than the greedy placement: it may be the best so far.
    if (!greedy.assignment.empty() &&
        (r.assignment.empty() || (greedy.cost < r.cost && !ev.Tied(greedy.cost, r.cost)))) {
      r.ties.assign(1, greedy.assignment);
      r.assignment = std::move(greedy.assignment);
      r.cost = greedy.cost;
      r.tie_count = 1;
    }
    r.status = SolveStatus::kStopped;
    r.message = "stopped after " + std::to_string(r.stats.nodes_expanded) + " placements";
  } else {
    r.status = SolveStatus::kOptimal;
    r.message = "all " + std::to_string(r.stats.nodes_expanded) + " placements evaluated; " +
                std::to_string(r.tie_count) + (r.tie_count == 1 ? " optimum" : " tied optima");
    r.stats.proven_bound = r.cost;
  }
  Finish(ev, r, t0);
  return r;
}

PlacementResult SolveGreedy(const PlacementEvaluator& ev, const StopCondition& stop) {
  const auto t0 = Clock::now();
  const int g = ev.num_agents(), m = ev.num_locations();
  const bool coloc = ev.problem().allow_colocation;
  std::vector<int> order(static_cast<std::size_t>(g));
  std::iota(order.begin(), order.end(), 0);
  const auto& var = ev.problem().variances;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return var[static_cast<std::size_t>(a)] < var[static_cast<std::size_t>(b)];
  });
  PlacementResult r;
  std::vector<int> a(static_cast<std::size_t>(g), -1);
  for (int j : order) {
    int best = -1;
    double best_cost = 0.0;
    for (int l = 0; l < m; ++l) {
      if (!coloc && std::find(a.begin(), a.end(), l) != a.end()) continue;
      a[static_cast<std::size_t>(j)] = l;
      const double c = ev.Cost(a);
      ++r.stats.nodes_expanded;
      if (best < 0 || (c < best_cost && !ev.Tied(c, best_cost))) best = l, best_cost = c;
    }
    a[static_cast<std::size_t>(j)] = best;
    r.cost = best_cost;
    if (stop.ShouldStop()) {
      r.status = SolveStatus::kStopped;
      r.message = "stopped before every agent was placed";
      Finish(ev, r, t0);
      return r;
    }
  }
  r.assignment = a;
  r.status = SolveStatus::kFeasible;
  r.message = "greedy: agents placed in ascending variance, each at its best location";
  Finish(ev, r, t0);
  return r;
}

PlacementResult SolveKOpt(const PlacementEvaluator& ev, std::vector<int> start, int k,
                          const StopCondition& stop) {
  const auto t0 = Clock::now();
  const int g = ev.num_agents(), m = ev.num_locations();
  const bool coloc = ev.problem().allow_colocation;
  PlacementResult r;
  bool start_ok = static_cast<int>(start.size()) == g && k >= 1;
  for (int l : start) start_ok = start_ok && l >= 0 && l < m;
  if (start_ok && !coloc && HasRepeat(start)) start_ok = false;
  if (!start_ok) {
    r.status = SolveStatus::kInvalid;
    r.message = "solver.start: expected one location index in [0, " + std::to_string(m) +
                ") per agent (" + std::to_string(g) + " agents)" +
                (coloc ? "" : ", no two agents at one location");
    return r;
  }
  k = std::min(k, g);
  std::vector<int> cur = std::move(start);
  double cur_cost = ev.Cost(cur);
  int moves = 0;
  bool stopped = false;
  for (;;) {
    std::vector<int> best;
    double best_cost = cur_cost;
    std::vector<int> trial = cur;
    for (std::uint32_t sub = 1; sub < (1u << g) && !stopped; ++sub) {
      const int size = std::popcount(sub);
      if (size > k) continue;
      std::vector<int> who;
      for (int j = 0; j < g; ++j)
        if (sub & (1u << j)) who.push_back(j);
      std::vector<int> digits(who.size(), 0);
      do {
        bool changed_all = true;  // moves where some agent stays are smaller moves, tried already
        for (std::size_t q = 0; q < who.size(); ++q) {
          trial[static_cast<std::size_t>(who[q])] = digits[q];
          changed_all = changed_all && digits[q] != cur[static_cast<std::size_t>(who[q])];
        }
        if (!changed_all || (!coloc && HasRepeat(trial))) continue;
        const double c = ev.Cost(trial);
        ++r.stats.nodes_expanded;
        if (c < best_cost && !ev.Tied(c, best_cost)) best = trial, best_cost = c;
        if (stop.Charge()) {
          stopped = true;
          break;
        }
      } while (NextTuple(digits, m));
      for (int j : who) trial[static_cast<std::size_t>(j)] = cur[static_cast<std::size_t>(j)];
    }
    if (best.empty() || stopped) {
      if (!best.empty()) cur = best, cur_cost = best_cost, ++moves;
      break;
    }
    cur = std::move(best);
    cur_cost = best_cost;
    ++moves;
  }
  r.assignment = cur;
  r.cost = cur_cost;
  r.status = stopped ? SolveStatus::kStopped : SolveStatus::kFeasible;
  r.message = std::to_string(k) + "-opt: " + std::to_string(moves) + " improving moves" +
              (stopped ? ", stopped" : ", local optimum");
  Finish(ev, r, t0);
  return r;
}

}  // namespace

Validation SolverOptions::Validate() const {
  if (k < 1) return FieldError{"solver.k", "at least 1 agent moved per move", std::to_string(k)};
  for (std::size_t i = 0; i < start.size(); ++i) {
    if (start[i] < 0) {
      return FieldError{FieldPath("solver.start", i, ""), "a location index >= 0",
                        std::to_string(start[i])};
    }
  }
  if (max_ties_listed < 1) return FieldError{"solver.max_ties_listed", "at least 1", "0"};
  return std::nullopt;
}

PlacementResult Solve(const PlacementProblem& problem, const SolverOptions& options,
                      const StopCondition& stop, const ProgressFn& progress) {
  PlacementResult r;
  if (r.RejectInvalid(problem.Validate()) || r.RejectInvalid(options.Validate())) return r;
  return Solve(PlacementEvaluator(problem), options, stop, progress);
}

PlacementResult Solve(const PlacementEvaluator& ev, const SolverOptions& options,
                      const StopCondition& stop, const ProgressFn& progress) {
  PlacementResult r;
  if (r.RejectInvalid(options.Validate())) return r;
  switch (options.kind) {
    case SolverKind::kExhaustive:
      return SolveExhaustive(ev, stop, progress, options.max_ties_listed);
    case SolverKind::kGreedy:
      return SolveGreedy(ev, stop);
    case SolverKind::kKOpt: {
      std::vector<int> start = options.start;
      if (start.empty()) start = SolveGreedy(ev, StopCondition()).assignment;
      return SolveKOpt(ev, std::move(start), options.k, stop);
    }
  }
  return {};
}

}  // namespace vigil::placement
