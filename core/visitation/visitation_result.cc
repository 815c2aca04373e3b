#include "core/visitation/visitation_result.h"

namespace vigil::visitation {

Eigen::VectorXd VisitationResult::VisitRates(int n) const {
  Eigen::VectorXd rates = Eigen::VectorXd::Zero(n);
  if (regime && regime->period_time > 0) {
    for (int j : regime->cycle) rates(j) += 1.0;
    return rates / regime->period_time;
  }
  const double t = EndTime();
  if (t <= 0) return rates;
  for (const auto& s : steps) rates(s.to) += 1.0;
  return rates / t;
}

}  // namespace vigil::visitation
