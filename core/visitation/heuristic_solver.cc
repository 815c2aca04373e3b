#include "core/visitation/heuristic_solver.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <functional>
#include <unordered_map>

#include "core/common/rng.h"
#include "core/visitation/next_visit.h"
#include "core/visitation/slack_dynamics.h"

namespace vigil::visitation {
namespace {

/// Chooses the next object from the post-visit state after `step` steps; adds its work to stats.
using Chooser = std::function<std::optional<int>(const SlackState& state, std::size_t step,
                                                 SolverStats& stats)>;

std::uint64_t StateHash(int at, std::uint64_t phase, const Eigen::VectorXd& x) {
  std::uint64_t h = Mix64(static_cast<std::uint64_t>(at) * 0x100000001b3ULL + phase);
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    std::uint64_t bits = 0;
    const double v = x(j);
    std::memcpy(&bits, &v, sizeof bits);
    h = Mix64(h ^ bits);
  }
  return h;
}

/// Steps between two progress reports.
constexpr std::size_t kProgressEverySteps = 4096;

/// The simulation loop shared by heuristics and cycle replays. `phase_of(step)` distinguishes
/// states that look alike but lead to different futures (the position in a replayed cycle).
VisitationResult Run(const VisitationProblem& problem, const std::string& name,
                     const Chooser& choose,
                     const std::function<std::uint64_t(std::size_t)>& phase_of,
                     const SimulationOptions& options, const StopCondition& stop,
                     const ProgressFn& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  VisitationResult res;
  res.solver = name;
  if (res.RejectInvalid(problem.Validate()) || res.RejectInvalid(options.Validate())) return res;
  const Eigen::VectorXd r = problem.Deadlines();
  const Eigen::MatrixXd travel = problem.TravelTimes();
  res.horizon = ResolveHorizon(problem, options);
  SlackState state = InitialState(problem);
  res.start = state.at;
  res.initial_slack = state.slack;

  // Post-visit states seen so far: hash -> step counts (0 = the initial state).
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> seen;
  seen[StateHash(state.at, phase_of(0), state.slack)].push_back(0);
  auto state_at = [&](std::size_t k) -> std::pair<int, const Eigen::VectorXd*> {
    if (k == 0) return {res.start, &res.initial_slack};
    return {res.steps[k - 1].to, &res.steps[k - 1].slack};
  };

  bool stopped = false, no_choice = false;
  while (state.time < res.horizon && res.steps.size() < options.max_steps) {
    if (stop.ShouldStop()) {
      stopped = true;
      break;
    }
    const std::size_t k = res.steps.size();
    const std::optional<int> next = choose(state, k, res.stats);
    if (!next || *next == state.at) {
      no_choice = true;
      res.message = "the heuristic chose no valid next object at step " + std::to_string(k + 1);
      break;
    }
    VisitStep rec;
    rec.step = static_cast<int>(k + 1);
    rec.from = state.at;
    rec.to = *next;
    rec.depart = state.time;
    const StepOutcome out = ApplyStep(state, *next, travel(rec.from, rec.to), r);
    if (out.overdue) {
      res.failure = VisitFailure{rec.step, out.overdue_time, out.overdue_object};
      res.margin = out.min_arrival_slack;
      break;
    }
    rec.arrive = state.time;
    rec.arrival_slack = out.arrival_slack;
    rec.min_slack = out.min_arrival_slack;
    rec.slack = state.slack;
    res.steps.push_back(std::move(rec));
    if (progress && res.steps.size() % kProgressEverySteps == 0) progress({res.steps.size(), 0});
    if (res.regime) continue;
    // Periodic regime: the post-visit state (position, slacks, phase) recurs exactly.
    auto& bucket = seen[StateHash(state.at, phase_of(k + 1), state.slack)];
    for (std::size_t k1 : bucket) {
      const auto [at1, x1] = state_at(k1);
      if (at1 != state.at || *x1 != state.slack || phase_of(k1) != phase_of(k + 1)) continue;
      PeriodicRegime reg;
      reg.transient_steps = static_cast<int>(k1);
      reg.transient_time = k1 == 0 ? 0.0 : res.steps[k1 - 1].arrive;
      reg.period_steps = static_cast<int>(k + 1 - k1);
      reg.period_time = state.time - reg.transient_time;
      for (std::size_t s = k1; s <= k; ++s) reg.cycle.push_back(res.steps[s].to);
      res.regime = std::move(reg);
      if (options.horizon <= 0) {
        // Automatic horizon: once periodic, three periods (and 10 x min deadline) show enough.
        const double enough = std::max(res.regime->transient_time + 3 * res.regime->period_time,
                                       10 * problem.MinDeadline());
        res.horizon = std::min(res.horizon, enough);
      }
      break;
    }
    if (res.regime && options.stop_at_period) break;
    if (!res.regime) bucket.push_back(k + 1);
  }

  if (res.failure) {
    res.status = SolveStatus::kFailed;
    res.message = "missed the deadline of object " + std::to_string(res.failure->object + 1) +
                  " during step " + std::to_string(res.failure->step);
  } else if (no_choice) {
    res.status = SolveStatus::kFailed;
  } else {
    if (res.regime) {
      res.status = SolveStatus::kFeasible;
      res.message = "periodic after " + std::to_string(res.regime->transient_steps) +
                    " steps: every deadline is met forever";
      res.margin = std::numeric_limits<double>::infinity();
      for (int s = 0; s < res.regime->period_steps; ++s) {
        res.margin = std::min(
            res.margin,
            res.steps[static_cast<std::size_t>(res.regime->transient_steps + s)].arrival_slack);
      }
    } else if (stopped) {
      res.status = SolveStatus::kStopped;
      res.message = "stopped at time " + std::to_string(state.time) + " before the horizon";
    } else {
      res.status = SolveStatus::kFeasible;
      res.message =
          res.steps.size() >= options.max_steps
              ? "no missed deadline in " + std::to_string(res.steps.size()) + " steps (step cap)"
              : "no missed deadline up to the horizon; no periodic regime found";
    }
    if (!res.regime) {
      for (const auto& s : res.steps) res.margin = std::min(res.margin, s.min_slack);
    }
  }
  res.stats.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace

double ResolveHorizon(const VisitationProblem& problem, const SimulationOptions& options) {
  if (options.horizon > 0) return options.horizon;
  double r_max = 0;
  for (const auto& o : problem.objects) r_max = std::max(r_max, o.deadline);
  return 20.0 * r_max;
}

VisitationResult SolveHeuristic(const VisitationProblem& problem, const Heuristic& heuristic,
                                const SimulationOptions& options, const StopCondition& stop,
                                const ProgressFn& progress) {
  NextVisitQuery q;
  q.deadlines = problem.Deadlines();
  q.travel = problem.TravelTimes();
  const Heuristic h = heuristic;
  auto choose = [&](const SlackState& s, std::size_t, SolverStats& stats) -> std::optional<int> {
    q.slack = s.slack;
    q.current_object = s.at;
    const NextVisitDecision d = DecideNextVisit(q, h, stop);
    stats.nodes_expanded += d.nodes;
    stats.nodes_pruned += d.pruned;
    return d.next;
  };
  return Run(
      problem, heuristic.Name(), choose, [](std::size_t) { return std::uint64_t{0}; }, options,
      stop, progress);
}

VisitationResult ReplayCycle(const VisitationProblem& problem, const std::vector<int>& cycle,
                             const SimulationOptions& options, const StopCondition& stop) {
  const std::size_t m = cycle.size();
  for (int c : cycle) {
    if (c < 0 || c >= problem.size()) {
      VisitationResult bad;
      bad.solver = "cycle";
      bad.status = SolveStatus::kInvalid;
      bad.message = "cycle: object index " + std::to_string(c) + " out of range";
      return bad;
    }
  }
  auto choose = [&](const SlackState&, std::size_t k, SolverStats&) -> std::optional<int> {
    if (m == 0) return std::nullopt;
    return cycle[k % m];
  };
  auto phase = [m](std::size_t k) { return static_cast<std::uint64_t>(m == 0 ? 0 : k % m); };
  return Run(problem, "cycle", choose, phase, options, stop, {});
}

}  // namespace vigil::visitation
