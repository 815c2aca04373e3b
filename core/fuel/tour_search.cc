#include "core/fuel/tour_search.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

namespace vigil::fuel {

namespace {

constexpr std::uint64_t kProgressEvery = 1u << 14;

/// Depth-first enumeration of periodic schedules (Algorithm 3.2), with the continuity test of
/// Algorithm 3.3 at every step and the closure test of Algorithm 3.4 when the schedule closes.
///
/// Times are arrival times from the first visit (t = 0). For every object the enumerator keeps
/// the time of its last visit (0 before its first visit: the gap then counts from the start, as
/// Algorithm 3.3 does with v_1 = v_2 = 1) and of its first visit; for the fuel the same for depots.
class Enumerator {
 public:
  enum class Mode { kTour, kCycle };

  Enumerator(const FuelProblem& problem, const SearchBounds& b, const Eigen::MatrixXd& travel,
             Mode mode, const StopCondition& stop, SearchCount* count,
             std::function<void(const std::vector<int>&)> on_found,
             std::function<void()> on_progress)
      : p_(problem),
        travel_(travel),
        mode_(mode),
        stop_(stop),
        count_(count),
        on_found_(std::move(on_found)),
        on_progress_(std::move(on_progress)),
        n_(static_cast<int>(problem.n())),
        m_(static_cast<int>(problem.LocationCount())),
        rf_(problem.Endurance()) {
    double scale = rf_;
    for (const auto& o : problem.objects) scale = std::max(scale, o.deadline);
    tol_ = 1e-9 * std::max(1.0, scale);
    nearest_depot_.assign(static_cast<std::size_t>(m_), std::numeric_limits<double>::infinity());
    for (int j = 0; j < m_; ++j) {
      for (int d = n_; d < m_; ++d) {
        if (d != j)
          nearest_depot_[static_cast<std::size_t>(j)] =
              std::min(nearest_depot_[static_cast<std::size_t>(j)], travel_(j, d));
      }
    }
    max_len_ = mode == Mode::kTour ? b.max_tour_visits : b.max_cycle_length;
    if (max_len_ == 0) max_len_ = std::numeric_limits<std::size_t>::max();
    lookahead_ = b.lookahead;
    max_found_ = mode == Mode::kTour && b.max_tours > 0 ? b.max_tours
                                                        : std::numeric_limits<std::uint64_t>::max();
  }

  /// Enumerates from `start` (tours: every object in turn; cycles: object 0 only). Iterative
  /// (an explicit stack of frames), so a schedule of any length (a deadline of 1e6 allows tours
  /// of hundreds of thousands of visits) costs heap memory, never the call stack.
  void Run(int start) {
    start_ = start;
    seq_.assign(1, start);
    t_ = 0.0;
    last_.assign(static_cast<std::size_t>(n_), 0.0);
    first_.assign(static_cast<std::size_t>(n_), -1.0);
    first_[static_cast<std::size_t>(start)] = 0.0;
    visited_ = 1;
    last_depot_ = 0.0;
    first_depot_ = -1.0;
    stack_.clear();
    if (!Enter()) return;
    stack_.emplace_back();
    while (!stack_.empty()) {
      Frame& f = stack_.back();
      if (f.applied >= 0) Undo(&f);
      const int j = NextChild(&f);
      if (j < 0) {
        stack_.pop_back();  // every extension of this partial schedule tried
        continue;
      }
      Apply(&f, j);
      if (lookahead_ && !LookAhead(j)) {
        ++count_->pruned;
        continue;  // undone at the top of the next iteration
      }
      if (!Enter()) return;  // Run() re-initialises everything, so no unwinding is needed
      stack_.emplace_back();
    }
  }

  bool aborted() const { return count_->cut; }

 private:
  /// One level of the depth-first search: the next location to try after seq_.back() and the
  /// state the applied visit overwrote.
  struct Frame {
    int next = 0;      ///< next candidate location
    int applied = -1;  ///< the location currently appended to seq_ (-1: none)
    double saved_t = 0.0, saved_last = 0.0, saved_first = 0.0;
    int saved_visited = 0;
  };

  double Deadline(int i) const { return p_.objects[static_cast<std::size_t>(i)].deadline; }

  /// A partial schedule seq_ that passed continuity: counts it, charges the stop condition and
  /// records it when it closes. Returns false when the search must stop.
  bool Enter() {
    ++count_->explored;
    if (count_->explored % kProgressEvery == 0 && on_progress_) on_progress_();
    if (stop_.Charge()) {
      count_->cut = true;
      return false;
    }
    const int c = seq_.back();
    if (c != start_ && TryClose(c)) {
      ++count_->found;
      on_found_(seq_);
      if (count_->found >= max_found_) {
        count_->cut = true;
        return false;
      }
    }
    return true;
  }

  /// The next extension of seq_ that passes continuity (Algorithm 3.3), or -1.
  int NextChild(Frame* f) {
    if (seq_.size() >= max_len_) return -1;
    const int c = seq_.back();
    while (f->next < m_) {
      const int j = f->next++;
      if (j == c || (mode_ == Mode::kTour && j == start_)) continue;  // (3.22); tours: Alg 3.2
      if (Continuity(c, j)) return j;
      ++count_->pruned;
    }
    return -1;
  }

  /// Appends the visit to j, saving what it overwrites in `f`.
  void Apply(Frame* f, int j) {
    const int c = seq_.back();
    f->applied = j;
    f->saved_t = t_;
    f->saved_last = j < n_ ? last_[static_cast<std::size_t>(j)] : last_depot_;
    f->saved_first = j < n_ ? first_[static_cast<std::size_t>(j)] : first_depot_;
    f->saved_visited = visited_;
    t_ += travel_(c, j);
    if (j < n_) {
      auto& first = first_[static_cast<std::size_t>(j)];
      if (first < 0.0) first = t_, ++visited_;
      last_[static_cast<std::size_t>(j)] = t_;
    } else {
      if (first_depot_ < 0.0) first_depot_ = t_;
      last_depot_ = t_;
    }
    seq_.push_back(j);
  }

  /// Removes the visit Apply() appended.
  void Undo(Frame* f) {
    const int j = f->applied;
    seq_.pop_back();
    t_ = f->saved_t;
    visited_ = f->saved_visited;
    if (j < n_) {
      last_[static_cast<std::size_t>(j)] = f->saved_last;
      first_[static_cast<std::size_t>(j)] = f->saved_first;
    } else {
      last_depot_ = f->saved_last, first_depot_ = f->saved_first;
    }
    f->applied = -1;
  }

  /// Algorithm 3.3 for the step c -> j: the gap since the last visit of every object (since the
  /// start if not yet visited) within its deadline (3.25), and since the last depot within r_f
  /// (3.26).
  bool Continuity(int c, int j) const {
    const double t = t_ + travel_(c, j);
    if (t - last_depot_ > rf_ + tol_) return false;
    for (int i = 0; i < n_; ++i) {
      if (t - last_[static_cast<std::size_t>(i)] > Deadline(i) + tol_) return false;
    }
    return true;
  }

  /// After arriving at j: every object i != j must still be reachable in time, whether it is
  /// visited again (gap >= t - last_i + h(j,i)/v) or not (the closure gap is at least as long, by
  /// the triangle inequality); likewise some depot within the remaining endurance.
  bool LookAhead(int j) const {
    for (int i = 0; i < n_; ++i) {
      if (i == j) continue;
      if (t_ - last_[static_cast<std::size_t>(i)] + travel_(j, i) > Deadline(i) + tol_)
        return false;
    }
    if (j < n_ && t_ - last_depot_ + nearest_depot_[static_cast<std::size_t>(j)] > rf_ + tol_) {
      return false;
    }
    return true;
  }

  /// Algorithm 3.4 for closing the period with the step c -> start: every object visited, at least
  /// one depot, wrap-around gaps (3.27) and (3.28).
  bool TryClose(int c) const {
    if (visited_ < n_ || first_depot_ < 0.0) return false;
    const double period = t_ + travel_(c, start_);
    if (period - last_depot_ + first_depot_ > rf_ + tol_) return false;
    for (int i = 0; i < n_; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if (period - last_[k] + first_[k] > Deadline(i) + tol_) return false;
    }
    return true;
  }

  const FuelProblem& p_;
  const Eigen::MatrixXd& travel_;
  Mode mode_;
  const StopCondition& stop_;
  SearchCount* count_;
  std::function<void(const std::vector<int>&)> on_found_;
  std::function<void()> on_progress_;
  int n_, m_;
  double rf_, tol_ = 0.0;
  std::vector<double> nearest_depot_;
  std::size_t max_len_ = 0;
  bool lookahead_ = true;
  std::uint64_t max_found_ = 0;

  int start_ = 0;
  std::vector<int> seq_;
  double t_ = 0.0;
  std::vector<double> last_, first_;
  int visited_ = 0;
  double last_depot_ = 0.0, first_depot_ = -1.0;
  std::vector<Frame> stack_;
};

/// A cyclic schedule is reported once: as the lexicographically smallest of its rotations that
/// start at object 0, and only if it is not a repetition of a shorter schedule.
bool IsCanonicalRotation(const std::vector<int>& s) {
  const std::size_t len = s.size();
  for (std::size_t r = 1; r < len; ++r) {
    if (s[r] != s[0]) continue;
    int cmp = 0;
    for (std::size_t k = 0; k < len && cmp == 0; ++k) {
      const int a = s[(r + k) % len], b = s[k];
      cmp = a < b ? -1 : (a > b ? 1 : 0);
    }
    if (cmp <= 0) return false;  // a smaller rotation, or a power of a shorter schedule
  }
  return true;
}

/// Replays `s` and cross-checks its purchases against the LP; throws std::logic_error on a bug.
void Certify(const FuelProblem& problem, PricedSchedule* s) {
  s->replay = ReplaySchedule(problem, s->visits, s->legs, s->plan);
  const PurchasePlan lp = SolvePurchasesLp(s->legs);
  const double scale = std::max(1.0, std::abs(s->plan.cost));
  if (!lp.feasible || std::abs(lp.cost - s->plan.cost) > 1e-6 * scale) {
    std::ostringstream m;
    m << "the exact purchase cost " << s->plan.cost << " and the LP's " << lp.cost << " disagree ("
      << lp.reason << ")";
    throw std::logic_error(m.str());
  }
}

}  // namespace

const PricedSchedule* FuelResult::Best() const {
  if (best_tour && (!best_cycle || !Better(*best_cycle, *best_tour))) return &*best_tour;
  return best_cycle ? &*best_cycle : nullptr;
}

bool Better(const PricedSchedule& a, const PricedSchedule& b) {
  const double tol = 1e-9 * std::max({1.0, std::abs(a.cost_rate), std::abs(b.cost_rate)});
  if (a.cost_rate < b.cost_rate - tol) return true;
  if (a.cost_rate > b.cost_rate + tol) return false;
  if (a.duration < b.duration - 1e-9 * std::max(1.0, b.duration)) return true;
  if (a.duration > b.duration + 1e-9 * std::max(1.0, b.duration)) return false;
  if (a.visits.size() != b.visits.size()) return a.visits.size() < b.visits.size();
  return a.visits < b.visits;
}

std::optional<PricedSchedule> PriceSchedule(const FuelProblem& problem,
                                            const std::vector<int>& visits,
                                            const Eigen::MatrixXd& travel) {
  PricedSchedule s;
  s.visits = visits;
  s.legs = ExtractLegs(problem, visits, travel);
  s.plan = SolvePurchasesExact(s.legs);
  if (!s.plan.feasible) return std::nullopt;
  for (std::size_t k = 0; k < visits.size(); ++k) {
    s.duration += travel(visits[k], visits[(k + 1) % visits.size()]);
  }
  s.cost_rate = s.plan.cost / s.duration;
  return s;
}

bool SatisfiesContinuityAndClosure(const FuelProblem& problem, const std::vector<int>& visits,
                                   const Eigen::MatrixXd& travel) {
  const std::size_t len = visits.size();
  if (len < 2) return false;
  // Arrival times over two periods; gaps between consecutive visits of each object and depot.
  const std::size_t n = problem.n();
  std::vector<double> last(n + 1, -1.0);  // index n: any depot
  double t = 0.0;
  double tol = 1e-9 * std::max(1.0, problem.Endurance());
  for (const auto& o : problem.objects) tol = std::max(tol, 1e-9 * o.deadline);
  for (std::size_t k = 0; k <= 2 * len; ++k) {
    const int loc = visits[k % len];
    if (k > 0) {
      const int prev = visits[(k - 1) % len];
      if (prev == loc) return false;
      t += travel(prev, loc);
    }
    const std::size_t slot = problem.IsDepot(loc) ? n : static_cast<std::size_t>(loc);
    const double limit = slot == n ? problem.Endurance() : problem.Deadline(loc);
    if (last[slot] >= 0.0 && t - last[slot] > limit + tol) return false;
    last[slot] = t;
  }
  for (double l : last) {
    if (l < 0.0) return false;  // an object (or every depot) never visited
  }
  return true;
}

FuelResult Solve(const FuelProblem& problem, const SearchBounds& options, const StopCondition& stop,
                 const ProgressFn& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  FuelResult r;
  if (r.RejectInvalid(problem.Validate()) || r.RejectInvalid(options.Validate())) return r;
  r.infeasible_reason = SimpleInfeasibilityReason(problem);
  if (!r.infeasible_reason.empty()) {
    r.status = SolveStatus::kInfeasible;
    r.message = "no path exists: " + r.infeasible_reason;
    return r;
  }
  const Eigen::MatrixXd travel = problem.TravelTimes();
  const std::size_t keep = options.keep_tours;
  auto on_progress = [&] {
    if (progress) progress({r.tours.explored + r.cycles.explored, 0});
  };
  auto consider = [&](std::optional<PricedSchedule>* best, const std::vector<int>& visits,
                      bool keep_it) {
    auto priced = PriceSchedule(problem, visits, travel);
    if (!priced) {
      throw std::logic_error("a schedule passing (3.25)-(3.28) has no feasible purchases: " +
                             SolvePurchasesExact(ExtractLegs(problem, visits, travel)).reason);
    }
    if (keep_it && keep > 0) {
      auto& k = r.kept_tours;
      auto at = std::upper_bound(k.begin(), k.end(), *priced, Better);
      if (static_cast<std::size_t>(at - k.begin()) < keep) {
        k.insert(at, *priced);
        if (k.size() > keep) k.pop_back();
      }
    }
    if (!*best || Better(*priced, **best)) *best = std::move(priced);
  };

  r.tours.ran = true;
  {
    Enumerator e(
        problem, options, travel, Enumerator::Mode::kTour, stop, &r.tours,
        [&](const std::vector<int>& v) { consider(&r.best_tour, v, true); }, on_progress);
    for (int s = 0; s < static_cast<int>(problem.n()) && !e.aborted(); ++s) e.Run(s);
  }
  if (options.max_cycle_length > 0) {
    r.cycles.ran = true;
    if (r.tours.cut && stop.ShouldStop()) {
      r.cycles.cut = true;
    } else {
      Enumerator e(
          problem, options, travel, Enumerator::Mode::kCycle, stop, &r.cycles,
          [&](const std::vector<int>& v) {
            if (!IsCanonicalRotation(v)) {
              --r.cycles.found;  // counted once, under its canonical rotation
              return;
            }
            consider(&r.best_cycle, v, false);
          },
          on_progress);
      e.Run(0);
    }
  }
  // Nothing is reported before it has been replayed and its purchases cross-checked.
  if (r.best_tour) Certify(problem, &*r.best_tour);
  if (r.best_cycle) Certify(problem, &*r.best_cycle);
  r.cycle_wins =
      r.best_cycle &&
      (!r.best_tour || r.best_cycle->cost_rate <
                           r.best_tour->cost_rate - 1e-9 * std::max(1.0, r.best_tour->cost_rate));

  std::ostringstream m;
  if (r.tours.cut) {
    r.status = SolveStatus::kStopped;
    m << "search cut after " << r.tours.found << " tours (" << r.tours.explored
      << " partial tours explored); "
      << (r.Best() ? "best found so far reported" : "no tour found yet");
  } else if (r.best_tour) {
    r.status = SolveStatus::kOptimal;
    m << "all " << r.tours.found << " tours found (" << r.tours.explored
      << " partial tours explored); minimum cost rate among them";
  } else if (r.best_cycle) {
    r.status = SolveStatus::kFeasible;
    m << "no tour as defined by the seed exists, but a general cyclic schedule does";
  } else {
    r.status = SolveStatus::kInfeasible;
    m << "no tour exists (all " << r.tours.explored << " partial tours explored)";
    if (r.cycles.ran && !r.cycles.cut) {
      m << " and no cyclic schedule of at most " << options.max_cycle_length << " visits";
    }
  }
  if (r.cycle_wins) m << "; a general cyclic schedule is cheaper than every tour";
  r.message = m.str();
  r.stats.nodes_expanded = r.tours.explored + r.cycles.explored;
  r.stats.nodes_pruned = r.tours.pruned + r.cycles.pruned;
  r.stats.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (r.status == SolveStatus::kOptimal) r.stats.proven_bound = r.best_tour->cost_rate;
  return r;
}

}  // namespace vigil::fuel
