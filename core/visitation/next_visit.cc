#include "core/visitation/next_visit.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "core/common/check.h"

namespace vigil::visitation {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// Extra room on every bound, so that rounding in a bound never prunes a path whose float score
/// would have counted (pruned and full enumeration must decide alike).
constexpr double kBoundSafety = 1e-9;
/// Work units charged to the stop condition at a time (charging is an atomic operation).
constexpr std::uint64_t kChargeBatch = 1024;

/// k-step lookahead by depth-first enumeration of paths, optionally branch and bound.
///
/// Score of a path i_1..i_k (times b_1..b_k), on the slack vector it produces:
///  - max-min: the minimum of (a) every destination's slack on arrival (before its reset) at
///    steps 1..k-1, and (b) every object's slack at the end, the last destination counted before
///    (kBeforeReset, eq. 3.16) or after (kAfterReset) its reset. For k = 2, kBeforeReset this is
///    exactly (3.16); for k = 1, kAfterReset it is min(r_i, min_{j != i} x_j - A) (3.13 read with
///    the reset, see docs/seed-notes.md).
///  - max-sum: the sum of every object's slack at the end, the last destination before or after
///    its reset; k = 2, kBeforeReset is (3.17), k = 1, kAfterReset is (3.14) read with the reset.
class Lookahead {
 public:
  Lookahead(const NextVisitQuery& q, const Heuristic& h, const StopCondition& stop)
      : q_(q), h_(h), stop_(stop), n_(static_cast<int>(q.slack.size())) {
    for (int j = 0; j < n_; ++j) {
      if (q.excluded.empty() || !q.excluded[static_cast<std::size_t>(j)]) active_.push_back(j);
    }
    after_reset_ = h.EffectiveFinalVisit() == FinalVisit::kAfterReset;
    depth_ = active_.size() >= 2 ? std::max(1, h.depth) : 1;
    // Smallest travel time into each object and overall, between eligible objects (bounds).
    in_min_.assign(static_cast<std::size_t>(n_), kInf);
    min_out_.assign(static_cast<std::size_t>(n_), kInf);
    for (int i : active_) {
      for (int j : active_) {
        if (i == j) continue;
        const double t = q.travel(i, j);
        in_min_[static_cast<std::size_t>(j)] = std::min(in_min_[static_cast<std::size_t>(j)], t);
        min_out_[static_cast<std::size_t>(i)] = std::min(min_out_[static_cast<std::size_t>(i)], t);
        t_min_ = std::min(t_min_, t);
      }
    }
    if (!std::isfinite(t_min_)) t_min_ = 0.0;
    state_.assign(static_cast<std::size_t>((depth_ + 1) * n_), 0.0);
    path_.assign(static_cast<std::size_t>(depth_), -1);
    best_.assign(static_cast<std::size_t>(n_), -kInf);
    best_path_.assign(static_cast<std::size_t>(n_), {});
    gains_.reserve(static_cast<std::size_t>(n_));
  }

  NextVisitDecision Run() {
    for (int j = 0; j < n_; ++j) state_[static_cast<std::size_t>(j)] = q_.slack(j);
    Expand(0, q_.current_object, kInf);
    NextVisitDecision d;
    d.nodes = nodes_;
    d.pruned = pruned_;
    d.stopped = stopped_;
    double top = -kInf;
    for (int j : active_) top = std::max(top, best_[static_cast<std::size_t>(j)]);
    if (top == -kInf) return d;  // no eligible object (or stopped before the first leaf)
    for (int j : active_) {
      if (best_[static_cast<std::size_t>(j)] >= top - kScoreTieTolerance) {
        d.next = j;
        d.score = best_[static_cast<std::size_t>(j)];
        d.path = best_path_[static_cast<std::size_t>(j)];
        break;
      }
    }
    return d;
  }

 private:
  std::size_t Idx(int j) const { return static_cast<std::size_t>(j); }
  /// Travel time of a step from `from` to `to`; the first step leaves from the agent's location.
  double Time(int level, int from, int to) const {
    if (level == 0 && q_.from_here.size() > 0) return q_.from_here(to);
    return q_.travel(from, to);
  }

  bool Charge() {
    if (++since_charge_ >= kChargeBatch) {
      since_charge_ = 0;
      if (stop_.Charge(kChargeBatch)) stopped_ = true;
    }
    return stopped_;
  }

  /// Expands the node after `level` steps at `cur` (state at level `level`), `fixed` = minimum
  /// of the destinations' slacks on arrival so far (max-min only).
  void Expand(int level, int cur, double fixed) {
    const double* y = &state_[Idx(level * n_)];
    const bool leaf_level = level == depth_ - 1;
    // Per-node summaries the leaf scores need in O(1).
    double min1 = kInf, min2 = kInf, sum = 0.0;
    int arg1 = -1;
    for (int j : active_) {
      const double v = y[Idx(j)];
      sum += v;
      if (v < min1) {
        min2 = min1;
        min1 = v;
        arg1 = j;
      } else if (v < min2) {
        min2 = v;
      }
    }
    const double n_act = static_cast<double>(active_.size());

    if (leaf_level) {
      for (int l : active_) {
        if (l == cur) continue;
        const double b = Time(level, cur, l);
        ++nodes_;
        double s;
        if (h_.kind == HeuristicKind::kMaxMinSlack) {
          if (after_reset_) {
            const double others = (l == arg1 ? min2 : min1) - b;
            s = std::min(fixed, std::min(q_.deadlines(l), others));
          } else {
            s = std::min(fixed, min1 - b);
          }
        } else {
          s = after_reset_ ? sum - (n_act - 1.0) * b - y[Idx(l)] + q_.deadlines(l)
                           : sum - n_act * b;
        }
        path_[Idx(level)] = l;
        const int first = path_[0];
        if (s > best_[Idx(first)]) {
          best_[Idx(first)] = s;
          best_path_[Idx(first)].assign(path_.begin(), path_.begin() + depth_);
          best_all_ = std::max(best_all_, s);
        }
        if (Charge()) return;
      }
      return;
    }

    // Internal node: children are partial paths. With pruning, compute each child's upper bound,
    // visit them best bound first and skip those that cannot change the decision.
    struct Child {
      int l;
      double b, fixed, bound;
    };
    std::vector<Child> children;
    children.reserve(active_.size());
    for (int l : active_) {
      if (l == cur) continue;
      const double b = Time(level, cur, l);
      const double child_fixed =
          h_.kind == HeuristicKind::kMaxMinSlack ? std::min(fixed, y[Idx(l)] - b) : 0.0;
      const double bound = h_.prune ? Bound(level + 1, l, y, b, child_fixed) : kInf;
      children.push_back({l, b, child_fixed, bound});
    }
    if (h_.prune) {
      std::stable_sort(children.begin(), children.end(),
                       [](const Child& a, const Child& c) { return a.bound > c.bound; });
    }
    double* child_state = &state_[Idx((level + 1) * n_)];
    for (const Child& c : children) {
      ++nodes_;
      path_[Idx(level)] = c.l;
      const int first = path_[0];
      if (h_.prune && (c.bound + kBoundSafety < best_all_ - kScoreTieTolerance ||
                       c.bound + kBoundSafety <= best_[Idx(first)])) {
        ++pruned_;
        continue;
      }
      for (int j = 0; j < n_; ++j) child_state[Idx(j)] = y[Idx(j)] - c.b;
      child_state[Idx(c.l)] = q_.deadlines(c.l);
      Expand(level + 1, c.l, c.fixed);
      if (stopped_ || Charge()) return;
    }
  }

  /// Upper bound on the score of every completion of the path whose last step (the `level`-th)
  /// goes to `at` taking `b`, from parent state `y`; `fixed` as in Expand.
  double Bound(int level, int at, const double* y, double b, double fixed) {
    const int remaining = depth_ - level;  // >= 1
    const double r_min = min_out_[Idx(at)] + (remaining - 1) * t_min_;
    auto value = [&](int j) { return j == at ? q_.deadlines(at) : y[Idx(j)] - b; };
    if (h_.kind == HeuristicKind::kMaxMinSlack) {
      // Object j ends (or is next reached) at most value_j - min(time to reach it, time left).
      double m1 = kInf, m2 = kInf;
      for (int j : active_) {
        const double v = value(j) - std::min(in_min_[Idx(j)], r_min);
        if (v < m1) {
          m2 = m1;
          m1 = v;
        } else if (v < m2) {
          m2 = v;
        }
      }
      // With kAfterReset one object (the last destination) may escape its decrease.
      return std::min(fixed, after_reset_ ? m2 : m1);
    }
    // Max-sum: end sum = S - n T + sum over objects reset in the remaining steps of (G_j + t_j),
    // G_j = r_j - y_j, t_j = time of j's last reset (<= T), T = remaining time >= r_min.
    double s = 0.0;
    gains_.clear();
    for (int j : active_) {
      const double v = value(j);
      s += v;
      gains_.push_back(q_.deadlines(j) - v);
    }
    const int resets =
        std::min<int>(after_reset_ ? remaining : remaining - 1, static_cast<int>(active_.size()));
    std::partial_sort(gains_.begin(), gains_.begin() + resets, gains_.end(),
                      [](double a, double c) { return a > c; });
    const double n_act = static_cast<double>(active_.size());
    // v distinct objects reset last at v distinct remaining steps: at least 0+1+..+(v-1) steps
    // follow those resets (1+..+v when the final step does not reset), each >= t_min.
    double best = s - n_act * r_min, acc = 0.0;
    for (int v = 1; v <= resets; ++v) {
      acc += gains_[Idx(v - 1)];
      const double after = after_reset_ ? 0.5 * v * (v - 1) : 0.5 * v * (v + 1);
      best = std::max(best, s + acc - (n_act - v) * r_min - after * t_min_);
    }
    return best;
  }

  const NextVisitQuery& q_;
  const Heuristic& h_;
  const StopCondition& stop_;
  int n_;
  std::vector<int> active_;
  bool after_reset_ = false;
  int depth_ = 1;
  std::vector<double> in_min_, min_out_;
  double t_min_ = kInf;
  std::vector<double> state_;
  std::vector<int> path_;
  std::vector<double> best_;
  std::vector<std::vector<int>> best_path_;
  std::vector<double> gains_;
  double best_all_ = -kInf;
  std::uint64_t nodes_ = 0, pruned_ = 0, since_charge_ = 0;
  bool stopped_ = false;
};

NextVisitDecision EarliestDeadline(const NextVisitQuery& q) {
  NextVisitDecision d;
  const int n = static_cast<int>(q.slack.size());
  double least = kInf;
  for (int j = 0; j < n; ++j) {
    if (j == q.current_object || (!q.excluded.empty() && q.excluded[static_cast<std::size_t>(j)])) {
      continue;
    }
    ++d.nodes;
    least = std::min(least, q.slack(j));
  }
  for (int j = 0; j < n && least < kInf; ++j) {
    if (j == q.current_object || (!q.excluded.empty() && q.excluded[static_cast<std::size_t>(j)])) {
      continue;
    }
    if (q.slack(j) <= least + kScoreTieTolerance) {
      d.next = j;
      d.score = q.slack(j);
      d.path = {j};
      break;
    }
  }
  return d;
}

}  // namespace

NextVisitDecision DecideNextVisit(const NextVisitQuery& query, const Heuristic& heuristic,
                                  const StopCondition& stop) {
  const auto n = query.slack.size();
  VIGIL_CHECK(query.deadlines.size() == n && query.travel.rows() == n && query.travel.cols() == n);
  VIGIL_CHECK(query.from_here.size() == 0 || query.from_here.size() == n);
  VIGIL_CHECK(query.excluded.empty() || query.excluded.size() == static_cast<std::size_t>(n));
  VIGIL_CHECK(query.current_object >= 0 || query.from_here.size() == n);
  if (heuristic.kind == HeuristicKind::kEarliestDeadline) return EarliestDeadline(query);
  NextVisitDecision d = Lookahead(query, heuristic, stop).Run();
  if (!d.next && d.stopped) {
    // Stopped before any complete path was scored: fall back to the least-slack object.
    NextVisitDecision edf = EarliestDeadline(query);
    edf.nodes = d.nodes;
    edf.stopped = true;
    return edf;
  }
  return d;
}

}  // namespace vigil::visitation
