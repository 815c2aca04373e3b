#pragma once
/// \file
/// Replays a periodic schedule with its purchases through the dynamics of the model: slack times
/// (3.9) and fuel (3.23), from the initial conditions (3.20) with f_0 as in (3.35). Every answer
/// vigil reports goes through ReplaySchedule() first; a replay that breaks a bound (a slack time
/// below 0, fuel outside [0, F], a period that does not return to its initial fuel) is a bug in
/// the search or the purchase solver, and ReplaySchedule() throws std::logic_error.

#include <stdexcept>
#include <vector>

#include "core/fuel/fuel_problem.h"
#include "core/fuel/fuel_purchase.h"

namespace vigil::fuel {

/// One sample of the mission state m(t) (3.18): slack times x_i and fuel f.
struct MissionSample {
  double time = 0.0;
  std::vector<double> slack;  ///< x_i(t), one per stationary object
  double fuel = 0.0;          ///< f(t)
};

struct Replay {
  double period = 0.0;           ///< τ(L): duration of one period
  double cost_per_period = 0.0;  ///< Σ c Δf over one period
  double initial_fuel = 0.0;     ///< f_0 = f(τ(L)) (3.35): fuel at the first visit
  std::vector<double>
      slack_margin;               ///< per object: min slack in the periodic regime = r_i - max gap
  double min_slack_margin = 0.0;  ///< smallest of slack_margin
  double min_fuel = 0.0;          ///< lowest fuel level on arrival anywhere (margin to 0)
  double max_fuel = 0.0;          ///< highest level after a purchase (F - max_fuel = margin to F)
  std::vector<MissionSample> samples;  ///< before and after every visit, `periods` periods
};

/// Replays `periods` (>= 2) periods of `visits` with `plan` (from ExtractLegs() of the same
/// schedule). Throws std::logic_error naming the broken bound if the schedule is not a path.
Replay ReplaySchedule(const FuelProblem& problem, const std::vector<int>& visits,
                      const DepotLegs& legs, const PurchasePlan& plan, int periods = 2);

}  // namespace vigil::fuel
