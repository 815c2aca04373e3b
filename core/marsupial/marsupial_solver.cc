#include "core/marsupial/marsupial_solver.h"

#include <nlopt.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/common/rng.h"

namespace vigil::marsupial {

Validation SolverOptions::Validate() const {
  if (starts < 1 || starts > 100000)
    return FieldError{"solver.starts", "an integer in [1, 100000]", std::to_string(starts)};
  // SLSQP's dense quasi-Newton step costs O(n^3) in the ~3 grid variables: beyond 128 segments
  // per phase a single start takes minutes.
  if (grid < 1 || grid > 128)
    return FieldError{"solver.grid", "an integer in [1, 128]", std::to_string(grid)};
  if (global_evaluations < 1)
    return FieldError{"solver.global_evaluations", "an integer >= 1",
                      std::to_string(global_evaluations)};
  if (refine < 1) return FieldError{"solver.refine", "an integer >= 1", std::to_string(refine)};
  if (max_evaluations < 10)
    return FieldError{"solver.max_evaluations", "an integer >= 10",
                      std::to_string(max_evaluations)};
  return std::nullopt;
}

namespace {

constexpr double kHuge = 1e20;  // returned for a path through the origin (integral = +infinity)

struct Context {
  const Transcription* tr;
  const StopCondition* stop;
  int evaluations = 0;
};

double ObjectiveFn(unsigned n, const double* x, double* grad, void* data) {
  auto* c = static_cast<Context*>(data);
  if (c->stop->ShouldStop()) throw nlopt::forced_stop();
  ++c->evaluations;
  const std::vector<double> xv(x, x + n);
  const double v = c->tr->Objective(xv, grad);
  if (std::isfinite(v)) return v;
  if (grad) std::fill(grad, grad + n, 0.0);
  return kHuge;
}

void ConstraintFn(unsigned m, double* result, unsigned n, const double* x, double* grad,
                  void* data) {
  auto* c = static_cast<Context*>(data);
  const std::vector<double> xv(x, x + n);
  c->tr->Constraints(xv, result, grad);
  for (unsigned i = 0; i < m; ++i) {
    if (!std::isfinite(result[i])) {
      result[i] = kHuge;
      if (grad) std::fill(grad + i * n, grad + (i + 1) * n, 0.0);
    }
  }
}

double Violation(const Transcription& tr, const std::vector<double>& x) {
  std::vector<double> c(static_cast<std::size_t>(tr.NumConstraints()));
  tr.Constraints(x, c.data(), nullptr);
  double v = 0.0;
  for (double ci : c) v = std::max(v, std::isfinite(ci) ? std::fabs(ci) : kHuge);
  return v;
}

/// One local run; `x` is the start on entry and the end point on return.
StartOutcome Local(const Transcription& tr, const SolverOptions& o, const StopCondition& stop,
                   nlopt::algorithm algorithm, int max_evaluations, std::vector<double>* x) {
  const auto n = static_cast<unsigned>(tr.size());
  nlopt::opt opt(algorithm, n);
  Context ctx{&tr, &stop};
  auto lb = tr.LowerBounds(), ub = tr.UpperBounds();
  if (algorithm == nlopt::GN_ISRES) {
    // A population method needs a bounded box: durations up to 8 time scales.
    for (int p = 0; p < tr.phases(); ++p) ub[static_cast<std::size_t>(p)] = 8.0;
    for (std::size_t i = static_cast<std::size_t>(tr.phases()); i < lb.size(); ++i)
      lb[i] = -M_PI, ub[i] = M_PI;
    opt.set_population(0);
  }
  opt.set_lower_bounds(lb);
  opt.set_upper_bounds(ub);
  opt.set_min_objective(ObjectiveFn, &ctx);
  opt.add_equality_mconstraint(
      ConstraintFn, &ctx,
      std::vector<double>(static_cast<std::size_t>(tr.NumConstraints()), o.feasibility * 0.1));
  opt.set_ftol_rel(o.ftol_rel);
  opt.set_xtol_rel(1e-14);
  opt.set_maxeval(max_evaluations);
  for (std::size_t i = 0; i < x->size(); ++i) (*x)[i] = std::clamp((*x)[i], lb[i], ub[i]);
  StartOutcome out;
  double f = 0.0;
  try {
    out.nlopt_code = static_cast<int>(opt.optimize(*x, f));
  } catch (const nlopt::forced_stop&) {
    out.nlopt_code = static_cast<int>(nlopt::FORCED_STOP);
  } catch (const nlopt::roundoff_limited&) {
    out.nlopt_code = static_cast<int>(nlopt::ROUNDOFF_LIMITED);
  } catch (const std::exception&) {
    out.nlopt_code = static_cast<int>(nlopt::FAILURE);
  }
  out.evaluations = ctx.evaluations;
  out.violation = Violation(tr, *x);
  out.cost = tr.Decode(*x).cost;
  out.feasible = std::isfinite(out.cost) && out.violation <= o.feasibility;
  if (!out.feasible && !std::isfinite(out.cost)) out.cost = std::numeric_limits<double>::infinity();
  return out;
}

}  // namespace

int CoarseGrid(int grid) {
  for (int d = std::min(grid - 1, std::max(2, grid / 4)); d >= 1; --d) {
    if (grid % d == 0) return d;
  }
  return grid;
}

std::vector<double> Refine(const Transcription& coarse, const Transcription& fine,
                           const std::vector<double>& x) {
  const int f = fine.grid() / coarse.grid();
  std::vector<double> y(static_cast<std::size_t>(fine.size()));
  for (int p = 0; p < fine.phases(); ++p)
    y[static_cast<std::size_t>(fine.DurationIndex(p))] =
        x[static_cast<std::size_t>(coarse.DurationIndex(p))];
  for (int k = 0; k < fine.phases() * fine.grid(); ++k)
    y[static_cast<std::size_t>(fine.CarrierHeadingIndex(k))] =
        x[static_cast<std::size_t>(coarse.CarrierHeadingIndex(k / f))];
  for (int k = 0; k < fine.grid(); ++k)
    y[static_cast<std::size_t>(fine.PassengerHeadingIndex(k))] =
        x[static_cast<std::size_t>(coarse.PassengerHeadingIndex(k / f))];
  return y;
}

std::vector<double> RandomStart(const Transcription& tr, std::uint64_t seed, std::uint64_t start) {
  Rng rng = MakeRng(seed, start);
  std::vector<double> x(static_cast<std::size_t>(tr.size()), 0.0);
  // Mission length in time scales, log-uniform in [0.1, 4].
  const double tf = std::exp(std::log(0.1) + Uniform01(rng) * std::log(40.0));
  const double kind = Uniform01(rng);
  double alpha = kind < 0.4 ? 0.0 : (kind < 0.6 ? tf : Uniform01(rng) * tf);
  x[0] = alpha;
  if (tr.phases() == 3) {
    const double split = Uniform01(rng);
    x[1] = (tf - alpha) * split;
    x[2] = (tf - alpha) * (1.0 - split);
  } else {
    x[1] = tf - alpha;
  }
  const auto K = static_cast<std::size_t>(tr.grid());
  auto fill = [&](std::size_t first) {
    double u = -M_PI + 2.0 * M_PI * Uniform01(rng);
    const bool straight = Uniform01(rng) < 0.5;
    for (std::size_t j = 0; j < K; ++j) {
      x[first + j] = u;
      if (!straight) u += 0.6 * (2.0 * Uniform01(rng) - 1.0);
    }
  };
  for (int p = 0; p < tr.phases(); ++p)
    fill(static_cast<std::size_t>(tr.CarrierHeadingIndex(p * tr.grid())));
  fill(static_cast<std::size_t>(tr.PassengerHeadingIndex(0)));
  return x;
}

namespace {

MarsupialResult SolveOnce(const MarsupialProblem& problem, const SolverOptions& options,
                          const StopCondition& stop, const ProgressFn& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  MarsupialResult r;
  r.global_stage_cost = std::numeric_limits<double>::infinity();
  if (r.RejectInvalid(problem.Validate()) || r.RejectInvalid(options.Validate())) return r;
  const Transcription tr(problem, options.grid);
  double best = std::numeric_limits<double>::infinity();
  std::uint64_t evaluations = 0;
  bool stopped = false;
  auto consider = [&](const StartOutcome& s, const std::vector<double>& x) {
    if (s.feasible && s.cost < best) {
      best = s.cost;
      r.x = x;
    }
  };
  if (options.global == GlobalStage::kIsres && !stop.ShouldStop()) {
    std::vector<double> x = RandomStart(tr, options.seed, 1000000007ULL);
    const StartOutcome g =
        Local(tr, options, stop, nlopt::GN_ISRES, options.global_evaluations, &x);
    evaluations += static_cast<std::uint64_t>(g.evaluations);
    const StartOutcome s = Local(tr, options, stop, nlopt::LD_SLSQP, options.max_evaluations, &x);
    evaluations += static_cast<std::uint64_t>(s.evaluations);
    r.global_stage_cost = s.feasible ? s.cost : std::numeric_limits<double>::infinity();
    consider(s, x);
  }
  const int coarse_grid = options.coarse_to_fine ? CoarseGrid(options.grid) : options.grid;
  const Transcription coarse(problem, coarse_grid);
  const bool two_stage = coarse_grid < options.grid;
  std::vector<std::vector<double>> points;  // each start's end point on the full grid
  for (int i = 0; i < options.starts; ++i) {
    if (stop.ShouldStop()) {
      stopped = true;
      break;
    }
    std::vector<double> x = RandomStart(coarse, options.seed, static_cast<std::uint64_t>(i));
    StartOutcome s = Local(coarse, options, stop, nlopt::LD_SLSQP, options.max_evaluations, &x);
    evaluations += static_cast<std::uint64_t>(s.evaluations);
    if (two_stage) {
      x = Refine(coarse, tr, x);  // the same trajectory: cost and constraints as on `coarse`
      s.violation = Violation(tr, x);
      s.feasible = s.feasible && s.violation <= options.feasibility;
    }
    r.starts.push_back(s);
    if (s.nlopt_code == static_cast<int>(nlopt::FORCED_STOP)) stopped = true;
    if (!two_stage) consider(s, x);  // two stages: only points polished on the full grid count
    points.push_back(std::move(x));
    if (progress) {
      progress({static_cast<std::uint64_t>(i + 1), static_cast<std::uint64_t>(options.starts)});
    }
  }
  if (two_stage && !stopped) {
    // Polish the best feasible coarse points on the full grid (ties: the lower start first).
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < r.starts.size(); ++i)
      if (r.starts[i].feasible) order.push_back(i);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return r.starts[a].cost < r.starts[b].cost;
    });
    // At least `refine` polished, and on until one of them is feasible.
    int polished = 0;
    for (const std::size_t i : order) {
      if (polished >= options.refine && !r.x.empty()) break;
      if (stop.ShouldStop()) {
        stopped = true;
        break;
      }
      ++polished;
      std::vector<double> x = points[i];
      StartOutcome s = Local(tr, options, stop, nlopt::LD_SLSQP, options.max_evaluations, &x);
      evaluations += static_cast<std::uint64_t>(s.evaluations);
      if (s.nlopt_code == static_cast<int>(nlopt::FORCED_STOP)) stopped = true;
      s.evaluations += r.starts[i].evaluations;
      s.refined = true;
      r.starts[i].refined = true;
      if (s.feasible) {
        r.starts[i] = s;
        consider(s, x);
      }
    }
  }
  r.stats.nodes_expanded = evaluations;
  for (const auto& s : r.starts) {
    if (!s.feasible) continue;
    ++r.feasible_starts;
    if (s.cost <= best * (1.0 + options.agreement)) ++r.agreeing_starts;
  }
  if (r.x.empty()) {
    r.status = stopped ? SolveStatus::kStopped : SolveStatus::kFailed;
    r.message = stopped ? "stopped before any start reached a feasible point"
                        : "no start reached a feasible point";
  } else {
    r.trajectory = tr.Decode(r.x);
    r.cost = r.trajectory.cost;
    r.violation = Violation(tr, r.x);
    r.released = r.x[1] > 1e-9 * r.trajectory.final_time / tr.time_scale();
    r.released_at_once = r.released && r.x[0] <= 1e-9 * r.trajectory.final_time / tr.time_scale();
    r.conditions = EvaluateNecessaryConditions(problem, tr, r.x);
    r.degeneracy = ClassifyDegeneracy(problem, r.released, &r.degeneracy_note);
    r.status = stopped ? SolveStatus::kStopped : SolveStatus::kFeasible;
    r.message = "best of " + std::to_string(r.feasible_starts) + " feasible starts (of " +
                std::to_string(r.starts.size()) + "); " + std::to_string(r.agreeing_starts) +
                " agree with it; necessary conditions " + (r.conditions.Passed() ? "hold" : "FAIL");
  }
  r.stats.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace

MarsupialResult Solve(const MarsupialProblem& problem, const SolverOptions& options,
                      const StopCondition& stop, const ProgressFn& progress) {
  MarsupialResult r = SolveOnce(problem, options, stop, progress);
  const bool two_stage = options.coarse_to_fine && CoarseGrid(options.grid) < options.grid;
  if (!two_stage || r.status == SolveStatus::kInvalid || r.status == SolveStatus::kStopped ||
      (r.HasAnswer() && r.conditions.Passed()))
    return r;
  // The coarse stage can miss what the full grid finds (a U-turn for recovery, a degenerate
  // optimum left where the polish found it flat): then every start runs on the full grid, as
  // without coarse_to_fine, and the coarse stage's work is added to the count.
  SolverOptions full = options;
  full.coarse_to_fine = false;
  MarsupialResult f = SolveOnce(problem, full, stop, progress);
  f.stats.nodes_expanded += r.stats.nodes_expanded;
  f.stats.wall_seconds += r.stats.wall_seconds;
  f.message += " (the coarse-to-fine stage " +
               std::string(r.HasAnswer() ? "failed the necessary conditions" : "found no answer") +
               ": every start re-run on the full grid)";
  return f;
}

}  // namespace vigil::marsupial
