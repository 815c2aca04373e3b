#pragma once
/// \file
/// What every visitation solver returns (heuristic simulation and exact search alike): the
/// SolveSummary head (status, message, statistics) and the answer - the visits made, the first
/// missed deadline if any, the periodic regime (Theorem 3.1.3) and the margin.
///
/// Status meanings here: kFeasible = a heuristic met every deadline up to the horizon (proven for
/// all time when `regime` is set: the post-visit state repeated, so the run repeats forever);
/// kFailed = a heuristic missed a deadline (`failure`); kOptimal = the exact search proved the
/// instance feasible (`regime` holds its cycle); kInfeasible = it proved no infinite visit
/// sequence meets every deadline; kStopped = the stop condition fired first.

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/common/solve_status.h"

namespace vigil::visitation {

/// One step of a run: from `from` at `depart` to `to` at `arrive`.
struct VisitStep {
  int step = 0;  ///< k + 1 (the first step is 1).
  int from = 0, to = 0;
  double depart = 0, arrive = 0;
  double arrival_slack = 0;  ///< x_to on arrival, before its reset.
  double min_slack = 0;      ///< min_j x_j on arrival (before the reset): the step's tightness.
  Eigen::VectorXd slack;     ///< Every object's slack after the visit (x(tau(k+1))).
};

/// The repeating part of a run: after `transient_steps` steps (time `transient_time`) the
/// post-visit state recurs every `period_steps` steps (time `period_time`), visiting `cycle`.
struct PeriodicRegime {
  int transient_steps = 0;
  double transient_time = 0;
  int period_steps = 0;
  double period_time = 0;
  std::vector<int>
      cycle;  ///< Objects visited in one period, in order (the last = the first's predecessor).
};

struct VisitFailure {
  int step = 0;     ///< The step during which a deadline is missed (1-based).
  double time = 0;  ///< When the slack of `object` reaches zero.
  int object = -1;
};

struct VisitationResult : SolveSummary {
  std::string solver;             ///< "edf", "mm2", ..., "exact".
  int start = 0;                  ///< Start object index.
  Eigen::VectorXd initial_slack;  ///< x(0) = r (3.5).
  std::vector<VisitStep> steps;   ///< The run (exact search: one period of its cycle from x(0)).
  std::optional<VisitFailure> failure;
  std::optional<PeriodicRegime> regime;
  double horizon = 0;  ///< Time the run was asked to reach (0 for the exact search).
  /// Least slack on arrival: over the periodic cycle when there is one, else over the run.
  double margin = std::numeric_limits<double>::infinity();

  double EndTime() const { return steps.empty() ? 0.0 : steps.back().arrive; }
  /// Visits per unit time of every object: over one period when periodic, else over the run.
  Eigen::VectorXd VisitRates(int n) const;
};

}  // namespace vigil::visitation
