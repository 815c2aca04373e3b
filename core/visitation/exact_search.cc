#include "core/visitation/exact_search.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <numeric>
#include <utility>

#include "core/visitation/heuristic_solver.h"
#include "core/visitation/slack_dynamics.h"

namespace vigil::visitation {
namespace {

/// The dead slack vectors of one position, indexed for the query "does some dead d satisfy
/// d >= y componentwise" (y is then dead too: monotonicity of (3.6)-(3.7), exact_search.h).
/// Every dead state is compared (no scan window), so dominance pruning is complete.
///
/// Index: new vectors go to a small unindexed buffer; a full buffer is merged with the static
/// k-d trees of at most its size into one new tree (the logarithmic method: each vector is
/// rebuilt O(log N) times). Each tree node keeps the componentwise minimum and maximum of its
/// vectors: a query skips a node whose maximum does not dominate y and answers at once at a node
/// whose minimum does, so most queries open a few nodes instead of scanning every dead state.
class DeadSet {
 public:
  explicit DeadSet(int n) : n_(static_cast<std::size_t>(n)) {}

  /// A vector w >= y componentwise such that every vector <= w is dominated by a stored one (a
  /// stored vector, or the componentwise minimum of a k-d node's), or nullptr when none is.
  const double* Dominates(const double* y) const {
    for (std::size_t v = buffer_.size() / n_; v-- > 0;) {  // newest first
      if (Geq(&buffer_[v * n_], y)) return &buffer_[v * n_];
    }
    for (std::size_t t = trees_.size(); t-- > 0;) {  // smallest (newest) tree first
      if (const double* w = Query(trees_[t], 0, y)) return w;
    }
    return nullptr;
  }

  /// Adds d: every vector <= d is dead.
  void Insert(const double* d) {
    buffer_.insert(buffer_.end(), d, d + n_);
    if (buffer_.size() < kBuffer * n_) return;
    std::vector<double> points = std::move(buffer_);
    buffer_.clear();
    // Trees are kept in decreasing size: merge the trailing ones no larger than the batch.
    while (!trees_.empty() && trees_.back().points.size() <= points.size()) {
      const auto& p = trees_.back().points;
      points.insert(points.end(), p.begin(), p.end());
      trees_.pop_back();
    }
    trees_.push_back(Build(std::move(points)));
  }

 private:
  static constexpr std::size_t kBuffer = 32;  ///< unindexed vectors before a merge
  static constexpr std::size_t kLeaf = 8;     ///< vectors per k-d tree leaf

  struct Node {
    std::size_t begin = 0, end = 0;   ///< vectors [begin, end) of the tree's point array
    std::size_t left = 0, right = 0;  ///< children (0 = leaf; the root is node 0)
  };
  struct Tree {
    std::vector<double> points;  ///< flat, in k-d order
    std::vector<Node> nodes;
    std::vector<double> lo, hi;  ///< per node: componentwise min and max, flat
  };

  bool Geq(const double* a, const double* b) const {
    for (std::size_t j = 0; j < n_; ++j) {
      if (a[j] < b[j]) return false;
    }
    return true;
  }

  const double* Query(const Tree& t, std::size_t k, const double* y) const {
    // One pass over the node's box: no vector in it dominates y when its maximum does not; every
    // one does when its minimum does.
    const double* hi = &t.hi[k * n_];
    const double* lo = &t.lo[k * n_];
    bool all = true;
    for (std::size_t j = 0; j < n_; ++j) {
      if (hi[j] < y[j]) return nullptr;
      all = all && lo[j] >= y[j];
    }
    if (all) return lo;
    const Node& node = t.nodes[k];
    if (node.left == 0) {
      for (std::size_t v = node.begin; v < node.end; ++v) {
        if (Geq(&t.points[v * n_], y)) return &t.points[v * n_];
      }
      return nullptr;
    }
    if (const double* w = Query(t, node.right, y)) return w;
    return Query(t, node.left, y);
  }

  Tree Build(std::vector<double> flat) const {
    Tree t;
    const std::size_t count = flat.size() / n_;
    std::vector<std::size_t> order(count);
    for (std::size_t i = 0; i < count; ++i) order[i] = i;
    t.nodes.reserve(2 * count / kLeaf + 1);
    BuildNode(flat, order, 0, count, t);
    t.points.resize(flat.size());
    for (std::size_t i = 0; i < count; ++i)
      std::copy_n(&flat[order[i] * n_], n_, &t.points[i * n_]);
    return t;
  }

  /// Builds the node of order[begin, end) (indices into `flat`) and returns its number.
  std::size_t BuildNode(const std::vector<double>& flat, std::vector<std::size_t>& order,
                        std::size_t begin, std::size_t end, Tree& t) const {
    const std::size_t k = t.nodes.size();
    t.nodes.push_back({begin, end, 0, 0});
    t.lo.insert(t.lo.end(), &flat[order[begin] * n_], &flat[order[begin] * n_] + n_);
    t.hi.insert(t.hi.end(), &flat[order[begin] * n_], &flat[order[begin] * n_] + n_);
    for (std::size_t i = begin + 1; i < end; ++i) {
      for (std::size_t j = 0; j < n_; ++j) {
        const double v = flat[order[i] * n_ + j];
        t.lo[k * n_ + j] = std::min(t.lo[k * n_ + j], v);
        t.hi[k * n_ + j] = std::max(t.hi[k * n_ + j], v);
      }
    }
    if (end - begin <= kLeaf) return k;
    std::size_t dim = 0;  // split the widest coordinate at its median
    for (std::size_t j = 1; j < n_; ++j) {
      if (t.hi[k * n_ + j] - t.lo[k * n_ + j] > t.hi[k * n_ + dim] - t.lo[k * n_ + dim]) dim = j;
    }
    const std::size_t mid = begin + (end - begin) / 2;
    std::nth_element(
        order.begin() + static_cast<std::ptrdiff_t>(begin),
        order.begin() + static_cast<std::ptrdiff_t>(mid),
        order.begin() + static_cast<std::ptrdiff_t>(end),
        [&](std::size_t a, std::size_t b) { return flat[a * n_ + dim] < flat[b * n_ + dim]; });
    const std::size_t left = BuildNode(flat, order, begin, mid, t);
    const std::size_t right = BuildNode(flat, order, mid, end, t);
    t.nodes[k].left = left;
    t.nodes[k].right = right;
    return k;
  }

  std::size_t n_;
  std::vector<double> buffer_;  ///< Unindexed dead vectors, flat, oldest first.
  std::vector<Tree> trees_;     ///< Static k-d trees, largest (oldest) first.
};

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
        on_path_(static_cast<std::size_t>(n_)),
        dead_(static_cast<std::size_t>(n_), DeadSet(n_)) {}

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
        // Every state at f.at below its generalised vector is dead too: record that one, and
        // pass the constraint it puts on the parent up (the step parent -> f.at subtracts a).
        const double* w = &dead_bound_[f.offset];
        dead_[Idx(f.at)].Insert(w);
        if (frames_.size() >= 2) {
          const Frame& parent = frames_[frames_.size() - 2];
          Lift(parent, f.at, w);
        }
        store_.resize(f.offset);
        dead_bound_.resize(f.offset);
        on_path_[Idx(f.at)].pop_back();
        frames_.pop_back();
        continue;
      }
      const int at = f.at;
      const int l = f.children[f.next++];
      const double a = t_(at, l);
      const double* xs = &store_[f.offset];
      // The step itself must be on time (3.9), then every object must stay reachable.
      // A failed condition fails for every state of f.at whose slack is below a threshold in
      // the coordinates it reads (`why_`, in the child's slack): those bound f's dead vector.
      why_.clear();
      int late = -1;
      for (int j = 0; j < n_ && late < 0; ++j) {
        if (!(xs[Idx(j)] - a >= -kSlackTolerance)) late = j;
      }
      std::vector<double>& y = scratch_;
      y.assign(xs, xs + n_);
      for (auto& v : y) v -= a;
      y[Idx(l)] = r_(l);
      if (late >= 0 || !Reachable(l, y.data())) {
        double* bound = &dead_bound_[f.offset];
        if (late >= 0) {
          const double v = Greatest(a - kSlackTolerance, xs[Idx(late)],
                                    [a](double u) { return !(u - a >= -kSlackTolerance); });
          bound[Idx(late)] = std::min(bound[Idx(late)], v);
        }
        for (const auto& [j, limit] : why_)
          bound[Idx(j)] = std::min(bound[Idx(j)], Before(limit, a, xs[Idx(j)]));
        ++stats.nodes_pruned;
        continue;
      }
      // A state on the current path at the same position that y dominates closes a cycle.
      for (std::size_t g : on_path_[Idx(l)]) {  // in path order, as a scan of the path would
        if (!Dominates(y.data(), &store_[frames_[g].offset])) continue;
        std::vector<int> cycle;
        for (std::size_t h = g + 1; h < frames_.size(); ++h) cycle.push_back(frames_[h].move);
        cycle.push_back(l);
        return cycle;
      }
      if (const double* w = dead_[Idx(l)].Dominates(y.data())) {
        Lift(f, l, w);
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
  bool Reachable(int at, const double* y) {
    const double tol = -kSlackTolerance;
    for (int j = 0; j < n_; ++j) {
      if (j != at && y[Idx(j)] - t_(at, j) < tol) {
        const double t = t_(at, j);
        return Why({{j, Greatest(t + tol, y[Idx(j)], [t, tol](double u) { return u - t < tol; })}});
      }
    }
    for (int j = 0; j < n_; ++j) {
      if (j == at) continue;
      for (int k = j + 1; k < n_; ++k) {
        if (k == at) continue;
        const bool jk = y[Idx(j)] - t_(at, j) >= tol && y[Idx(k)] - t_(at, j) - t_(j, k) >= tol;
        const bool kj = y[Idx(k)] - t_(at, k) >= tol && y[Idx(j)] - t_(at, k) - t_(k, j) >= tol;
        if (!jk && !kj) return Why({Late(at, j, k, y, tol), Late(at, k, j, y, tol)});
      }
    }
    return SetsReachable(at, y);
  }

  /// Necessary condition for every set S_k of the k objects with the least slack (k >= 3; the
  /// pairs are checked exactly above): the walk from `at` that visits them, shortcut to S_k (no
  /// detour is faster), enters each of them once from `at` or another member, so it takes at
  /// least the sum over j in S_k of the least travel time into j from S_k + {at} \ {j}; the last
  /// of them is visited no earlier, and no later than the greatest slack in S_k.
  bool SetsReachable(int at, const double* y) {
    std::vector<int>& order = order_;
    order.clear();
    for (int j = 0; j < n_; ++j) {
      if (j != at) order.push_back(j);
    }
    std::sort(order.begin(), order.end(), [y](int a, int b) { return y[a] < y[b]; });
    std::vector<double>& into = into_;  // least travel time into order[i] from the set so far
    into.resize(order.size());
    double bound = 0.0;
    const double tol = 1e-6;  // far above the rounding of the sums; a miss only weakens pruning
    for (std::size_t k = 0; k < order.size(); ++k) {
      const int j = order[k];
      into[k] = t_(at, j);
      for (std::size_t i = 0; i < k; ++i) {
        const int o = order[i];
        into[k] = std::min(into[k], t_(o, j));
        const double better = std::min(into[i], t_(j, o));
        bound -= into[i] - better;
        into[i] = better;
      }
      bound += into[k];
      if (k >= 2 && bound > y[Idx(j)] + tol) {
        why_.clear();
        for (std::size_t i = 0; i <= k; ++i) {
          const int o = order[i];
          why_.emplace_back(o, Greatest(bound - tol, y[Idx(o)],
                                        [bound, tol](double u) { return bound > u + tol; }));
        }
        return false;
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

  /// Why the order `first`, `second` from `at` fails (it does): the first visit late, or else
  /// the second; the coordinate and the greatest slack there for which that part still fails.
  std::pair<int, double> Late(int at, int first, int second, const double* y, double tol) const {
    const double t1 = t_(at, first);
    if (!(y[Idx(first)] - t1 >= tol))
      return {first,
              Greatest(t1 + tol, y[Idx(first)], [t1, tol](double u) { return u - t1 < tol; })};
    const double t2 = t_(first, second);
    return {second, Greatest(t1 + t2 + tol, y[Idx(second)],
                             [t1, t2, tol](double u) { return !(u - t1 - t2 >= tol); })};
  }

  /// Records the coordinates a failed condition read, each with the greatest slack there for
  /// which it still fails; returns false.
  bool Why(std::initializer_list<std::pair<int, double>> reasons) {
    why_.assign(reasons.begin(), reasons.end());
    return false;
  }

  /// The greatest v found from `start` down in floating point for which `fails(v)` holds (a
  /// monotone condition: it holds below any value where it holds), and at least `known`, where it
  /// holds. `start` is the threshold in real arithmetic, so a few steps suffice (64 at most).
  template <class Fails>
  static double Greatest(double start, double known, Fails fails) {
    double v = start;
    for (int step = 0; step < 64 && v > known; ++step) {
      if (fails(v)) return v;
      v = std::nextafter(v, -std::numeric_limits<double>::infinity());
    }
    return known;
  }

  /// The greatest slack x'_j before a step of `a` whose result fl(x'_j - a) is at most `d`, and
  /// at least `x` (which meets it).
  static double Before(double d, double a, double x) {
    return Greatest(d + a, x, [d, a](double v) { return v - a <= d; });
  }

  /// The child of `parent` at `l` is dead for every slack vector <= w (w >= the child's): so is
  /// every state of `parent` whose child is, i.e. whose slack x' has fl(x'_j - a) <= w_j for
  /// j != l (x'_l does not matter: the visit resets it). The greatest such x'_j, found from
  /// w_j + a downwards in floating point, is at least the parent's own x_j, which meets it.
  void Lift(const Frame& parent, int l, const double* w) {
    const double a = t_(parent.at, l);
    const double* x = &store_[parent.offset];
    double* bound = &dead_bound_[parent.offset];
    for (int j = 0; j < n_; ++j) {
      if (j != l) bound[Idx(j)] = std::min(bound[Idx(j)], Before(w[Idx(j)], a, x[Idx(j)]));
    }
  }

  void Push(int at, int move, const double* x) {
    Frame f;
    f.at = at;
    f.move = move;
    f.offset = store_.size();
    store_.insert(store_.end(), x, x + n_);
    // No slack exceeds its deadline: r is the loosest bound a dead vector needs.
    for (int j = 0; j < n_; ++j) dead_bound_.push_back(r_(j));
    for (int j = 0; j < n_; ++j) {
      if (j != at) f.children.push_back(j);
    }
    std::stable_sort(f.children.begin(), f.children.end(),
                     [x](int a, int b) { return x[a] < x[b]; });
    on_path_[Idx(at)].push_back(frames_.size());
    frames_.push_back(std::move(f));
  }

  int n_;
  Eigen::VectorXd r_;
  Eigen::MatrixXd t_;
  const StopCondition& stop_;
  const ProgressFn& progress_;
  std::vector<Frame> frames_;
  std::vector<double> store_;  ///< Slack vectors of the frames, flat.
  /// Per frame, at its offset: the generalised dead vector so far, >= its slack vector; every
  /// state at its position below it is dead once the frame's children are all explored.
  std::vector<double> dead_bound_;
  /// The last failed condition: the coordinates it read, each with the greatest child slack there
  /// for which it still fails.
  std::vector<std::pair<int, double>> why_;
  /// Per position: the indices of the frames on the current path there, in path order.
  std::vector<std::vector<std::size_t>> on_path_;
  std::vector<DeadSet> dead_;  ///< Per position: the dead slack vectors.
  std::vector<double> scratch_;
  std::vector<int> order_;
  std::vector<double> into_;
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
