#include "core/visitation/slack_dynamics.h"

#include <algorithm>

namespace vigil::visitation {

SlackState InitialState(const VisitationProblem& problem) {
  SlackState s;
  s.at = problem.StartIndex();
  s.time = 0.0;
  s.slack = problem.Deadlines();
  return s;
}

StepOutcome ApplyStep(SlackState& state, int to, double travel_time,
                      const Eigen::VectorXd& deadlines) {
  StepOutcome out;
  Eigen::Index least = 0;
  const double min_before = state.slack.minCoeff(&least);
  out.min_arrival_slack = min_before - travel_time;
  out.arrival_slack = state.slack(to) - travel_time;
  if (out.min_arrival_slack < -kSlackTolerance) {
    out.overdue = true;
    out.overdue_object = static_cast<int>(least);
    out.overdue_time = state.time + std::max(0.0, min_before);
    return out;
  }
  state.slack.array() -= travel_time;
  state.slack(to) = deadlines(to);
  state.at = to;
  state.time += travel_time;
  return out;
}

}  // namespace vigil::visitation
