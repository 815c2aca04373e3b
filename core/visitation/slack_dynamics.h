#pragma once
/// \file
/// Slack-time dynamics of seed §3.1.1.3-3.1.1.5. After step k the agent is at object p(k) at time
/// tau(k) with slacks x(k). A step to u != p(k) (3.7) takes A = d_{p,u} / v (3.8); every slack
/// falls by A and the destination's resets to r_u (3.9). The step is *overdue* when some slack
/// would fall below zero before its reset, i.e. min_j x_j - A < 0 (the destination included:
/// it must be reached in time).

#include <Eigen/Core>

#include "core/visitation/visitation_problem.h"

namespace vigil::visitation {

/// A slack of -1e-9 still counts as met: the travel times are sums of rounded square roots and a
/// cycle that meets a deadline exactly must not fail on the last bit.
inline constexpr double kSlackTolerance = 1e-9;

/// The post-visit state y(k) = [p(k) tau(k)] with x(tau(k)) (3.3)-(3.4).
struct SlackState {
  int at = 0;             ///< p(k), object index.
  double time = 0;        ///< tau(k).
  Eigen::VectorXd slack;  ///< x(tau(k)), after the reset of p(k).
};

/// Initial conditions (3.5): at the start object, time 0, every slack at its deadline.
SlackState InitialState(const VisitationProblem& problem);

struct StepOutcome {
  bool overdue = false;
  int overdue_object = -1;       ///< First object whose slack reaches zero (when overdue).
  double overdue_time = 0;       ///< When it reaches zero: tau(k) + its slack (clamped at tau(k)).
  double arrival_slack = 0;      ///< The destination's slack on arrival, before its reset.
  double min_arrival_slack = 0;  ///< min_j x_j - A: the least slack at the end of the step.
};

/// Applies one step to `to` taking `travel_time` (3.6)-(3.9). When the step is overdue the state
/// is left unchanged and the outcome says who missed its deadline and when.
StepOutcome ApplyStep(SlackState& state, int to, double travel_time,
                      const Eigen::VectorXd& deadlines);

}  // namespace vigil::visitation
