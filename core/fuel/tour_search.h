#pragma once
/// \file
/// The minimum cost-rate path of seed §3.2.5: find every tour (Algorithms 3.2-3.4), buy fuel along
/// each at minimum cost (3.29)-(3.34, periodic version), pick the minimum cost per unit time
/// (3.35), replay it through the dynamics (3.23) and report it.
///
/// Two searches share one depth-first enumerator:
/// - the seed's tour search: sequences that start at a stationary object s, never revisit s and
///   end back at s, all objects visited, slack and fuel continuity (3.25)-(3.26) checked at every
///   step and closure (3.27)-(3.28) at the end. Finite because a tour lasts at most r_s;
/// - a general cyclic search: any periodic schedule of at most `max_cycle_length` visits, the
///   first object possibly revisited. It contains every tour (as a rotation) that is short enough,
///   so with a long enough bound it is never worse; it can be better (a tour as printed cannot
///   revisit its start and cannot last longer than r_s).

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/common/solve_status.h"
#include "core/common/stop_condition.h"
#include "core/fuel/fuel_problem.h"
#include "core/fuel/fuel_purchase.h"
#include "core/fuel/fuel_replay.h"

namespace vigil::fuel {

/// A periodic schedule with its purchases and replay: a candidate answer.
struct PricedSchedule {
  std::vector<int> visits;  ///< locations of one period; closes with visits.back() -> visits[0]
  DepotLegs legs;
  PurchasePlan plan;             ///< exact purchases (SolvePurchasesExact)
  double duration = 0.0;         ///< τ(L)
  double cost_rate = 0.0;        ///< plan.cost / duration (3.35)
  std::optional<Replay> replay;  ///< filled for reported schedules
};

/// Counters of one enumeration.
struct SearchCount {
  std::uint64_t found = 0;     ///< complete schedules satisfying (3.25)-(3.28)
  std::uint64_t explored = 0;  ///< partial schedules that passed the continuity test
  std::uint64_t pruned = 0;    ///< extensions rejected by continuity (or look-ahead)
  bool cut = false;            ///< stopped by the StopCondition or max_tours
  bool ran = false;
};

struct FuelResult : SolveSummary {
  SearchCount tours;                         ///< the seed's tour search
  SearchCount cycles;                        ///< the general cyclic search
  std::optional<PricedSchedule> best_tour;   ///< minimum cost rate among tours (3.35)
  std::optional<PricedSchedule> best_cycle;  ///< minimum cost rate among general schedules
  /// True when the best general schedule is strictly cheaper per unit time than every tour.
  bool cycle_wins = false;
  /// Best tours found (best first), up to options.keep_tours, each with its cost rate.
  std::vector<PricedSchedule> kept_tours;
  /// For an infeasible instance: the simple reason, when one exists.
  std::string infeasible_reason;
  /// The answer: the better of best_tour and best_cycle (nullptr when none).
  const PricedSchedule* Best() const;
};

/// Prices a periodic schedule (exact purchases); nullopt when no purchases keep the fuel in
/// [0, F] (a leg longer than the endurance or no depot).
std::optional<PricedSchedule> PriceSchedule(const FuelProblem& problem,
                                            const std::vector<int>& visits,
                                            const Eigen::MatrixXd& travel);

/// True when `visits` repeated forever satisfies the slack and fuel conditions (3.25)-(3.28)
/// (every object visited, at least one depot, no two consecutive visits to one location).
bool SatisfiesContinuityAndClosure(const FuelProblem& problem, const std::vector<int>& visits,
                                   const Eigen::MatrixXd& travel);

/// Orders candidates: lower cost rate, then shorter period, then fewer visits, then the
/// lexicographically smaller sequence of location indices (a deterministic tie-break).
bool Better(const PricedSchedule& a, const PricedSchedule& b);

/// Runs both searches (the cyclic one when options.max_cycle_length > 0), prices every schedule
/// found, replays the reported ones and cross-checks their purchases with the LP.
/// Status: kOptimal (tour search exhausted, best tour proven; stats.proven_bound = its cost rate,
/// a bound over tours, not over the general cyclic schedules), kInfeasible (exhausted, no tour),
/// kStopped (cut: best found so far), kInvalid (the problem or options failed Validate()).
/// `progress` gets the partial schedules explored (both searches), every few thousand nodes.
FuelResult Solve(const FuelProblem& problem, const SearchBounds& options,
                 const StopCondition& stop = {}, const ProgressFn& progress = {});

}  // namespace vigil::fuel
