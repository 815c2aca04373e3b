#include "core/visitation/exact_search.h"

#include <algorithm>
#include <chrono>
#include <numeric>

#include "core/visitation/heuristic_solver.h"
#include "core/visitation/slack_dynamics.h"

namespace vigil::visitation {
namespace {

/// Dead states compared per new state (newest first). Skipping older ones only weakens pruning
/// (never the answer) and keeps each check bounded when millions of states are dead.
constexpr std::size_t kDeadScan = 1024;

struct Frame {
  int at = 0;
  int move = -1;              ///< Object visited to reach this state (-1 for the root).
  std::size_t offset = 0;     ///< Slack vector in the flat state store.
  std::vector<int> children;  ///< Candidate next objects, most urgent first (EDF order).
  std::size_t next = 0;
};

class Search {
 public:
  Search(const VisitationProblem& p, const StopCondition& stop, const ProgressFn& progress)
      : n_(p.size()),
        r_(p.Deadlines()),
        t_(p.TravelTimes()),
        stop_(stop),
        progress_(progress),
        dead_(static_cast<std::size_t>(n_)) {}

  /// Returns the cycle segment (destinations, ending where it starts) or empty.
  std::vector<int> Run(int start, SolverStats& stats, bool& exhausted) {
    std::vector<double> x(static_cast<std::size_t>(n_));
    for (int j = 0; j < n_; ++j) x[Idx(j)] = r_(j);
    Push(start, -1, x.data());
    while (!frames_.empty()) {
      if (stop_.Charge()) {
        exhausted = false;
        break;
      }
      Frame& f = frames_.back();
      if (f.next == f.children.size()) {  // every child explored: no infinite path from here
        const double* xs = &store_[f.offset];
        auto& d = dead_[Idx(f.at)];
        d.insert(d.end(), xs, xs + n_);
        store_.resize(f.offset);
        frames_.pop_back();
        continue;
      }
      const int at = f.at;
      const int l = f.children[f.next++];
      const double a = t_(at, l);
      const double* xs = &store_[f.offset];
      // The step itself must be on time (3.9), then every object must stay reachable.
      bool ok = true;
      for (int j = 0; j < n_ && ok; ++j) ok = xs[Idx(j)] - a >= -kSlackTolerance;
      std::vector<double>& y = scratch_;
      y.assign(xs, xs + n_);
      for (auto& v : y) v -= a;
      y[Idx(l)] = r_(l);
      ok = ok && Reachable(l, y.data());
      if (!ok) {
        ++stats.nodes_pruned;
        continue;
      }
      // A state on the current path at the same position that y dominates closes a cycle.
      for (std::size_t g = 0; g < frames_.size(); ++g) {
        if (frames_[g].at != l || !Dominates(y.data(), &store_[frames_[g].offset])) continue;
        std::vector<int> cycle;
        for (std::size_t h = g + 1; h < frames_.size(); ++h) cycle.push_back(frames_[h].move);
        cycle.push_back(l);
        return cycle;
      }
      if (DominatedByDead(l, y.data())) {
        ++stats.nodes_pruned;
        continue;
      }
      if (++stats.nodes_expanded % kExactProgressEvery == 0 && progress_) {
        progress_({stats.nodes_expanded, 0});
      }
      const std::vector<double> child = y;
      Push(l, l, child.data());
    }
    return {};
  }

 private:
  std::size_t Idx(int j) const { return static_cast<std::size_t>(j); }

  /// Necessary condition for any feasible future from (at, y): every object can be reached
  /// directly in time, and every pair in one order or the other (Euclidean times: no detour is
  /// faster, so a failure here is a failure of every continuation).
  bool Reachable(int at, const double* y) const {
    const double tol = -kSlackTolerance;
    for (int j = 0; j < n_; ++j) {
      if (j != at && y[Idx(j)] - t_(at, j) < tol) return false;
    }
    for (int j = 0; j < n_; ++j) {
      if (j == at) continue;
      for (int k = j + 1; k < n_; ++k) {
        if (k == at) continue;
        const bool jk = y[Idx(j)] - t_(at, j) >= tol && y[Idx(k)] - t_(at, j) - t_(j, k) >= tol;
        const bool kj = y[Idx(k)] - t_(at, k) >= tol && y[Idx(j)] - t_(at, k) - t_(k, j) >= tol;
        if (!jk && !kj) return false;
      }
    }
    return true;
  }

  bool Dominates(const double* a, const double* b) const {
    for (int j = 0; j < n_; ++j) {
      if (a[Idx(j)] < b[Idx(j)]) return false;
    }
    return true;
  }

  bool DominatedByDead(int at, const double* y) const {
    const auto& d = dead_[Idx(at)];
    const std::size_t stride = Idx(n_);
    const std::size_t count = d.size() / stride;
    const std::size_t scan = std::min(count, kDeadScan);
    for (std::size_t i = 0; i < scan; ++i) {  // newest first
      if (Dominates(&d[(count - 1 - i) * stride], y)) return true;
    }
    return false;
  }

  void Push(int at, int move, const double* x) {
    Frame f;
    f.at = at;
    f.move = move;
    f.offset = store_.size();
    store_.insert(store_.end(), x, x + n_);
    for (int j = 0; j < n_; ++j) {
      if (j != at) f.children.push_back(j);
    }
    std::stable_sort(f.children.begin(), f.children.end(),
                     [x](int a, int b) { return x[a] < x[b]; });
    frames_.push_back(std::move(f));
  }

  int n_;
  Eigen::VectorXd r_;
  Eigen::MatrixXd t_;
  const StopCondition& stop_;
  const ProgressFn& progress_;
  std::vector<Frame> frames_;
  std::vector<double> store_;              ///< Slack vectors of the frames, flat.
  std::vector<std::vector<double>> dead_;  ///< Per position: dead slack vectors, flat.
  std::vector<double> scratch_;
};

}  // namespace

VisitationResult SolveExact(const VisitationProblem& problem, const StopCondition& stop,
                            const ProgressFn& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  VisitationResult res;
  res.solver = "exact";
  if (res.RejectInvalid(problem.Validate())) return res;
  const int start = problem.StartIndex();
  res.start = start;
  res.initial_slack = problem.Deadlines();
  bool exhausted = true;
  Search search(problem, stop, progress);
  std::vector<int> segment = search.Run(start, res.stats, exhausted);
  auto finish = [&] {
    res.stats.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return res;
  };
  if (segment.empty()) {
    res.status = exhausted ? SolveStatus::kInfeasible : SolveStatus::kStopped;
    res.message = exhausted ? "no infinite visit sequence meets every deadline (" +
                                  std::to_string(res.stats.nodes_expanded) + " states searched)"
                            : "stopped after " + std::to_string(res.stats.nodes_expanded) +
                                  " states without an answer";
    return finish();
  }
  // The segment visits every object; rotate it into a closed walk from the start object.
  const auto it = std::find(segment.begin(), segment.end(), start);
  std::vector<int> cycle(it + 1, segment.end());
  cycle.insert(cycle.end(), segment.begin(), it + 1);
  // Two passes from x(0): the second is the periodic regime, whose least slack is the margin.
  SimulationOptions replay;
  replay.horizon = std::numeric_limits<double>::infinity();
  replay.max_steps = 2 * cycle.size();
  const VisitationResult check = ReplayCycle(problem, cycle, replay, StopCondition());
  if (check.failure || !check.regime) {
    res.status = SolveStatus::kFailed;
    res.message = "internal error: the cycle found does not replay without a missed deadline";
    return finish();
  }
  res.status = SolveStatus::kOptimal;
  PeriodicRegime reg;
  reg.period_steps = static_cast<int>(cycle.size());
  reg.period_time = check.regime->period_time;
  reg.cycle = cycle;
  res.regime = reg;
  res.margin = check.margin;
  res.steps.assign(check.steps.begin(), check.steps.begin() + static_cast<long>(cycle.size()));
  res.message = "feasible: a cycle of " + std::to_string(cycle.size()) +
                " visits meets every deadline forever";
  return finish();
}

}  // namespace vigil::visitation
