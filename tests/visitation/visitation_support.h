#pragma once
// Helpers of the visitation tests (header-only: tests/<area>/ compiles only *_test.cc files):
// the shipped scenarios, random instances and an independent replay of visit sequences, written
// from the problem statement (3.5)-(3.9), not from the solver code.
#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/visitation/random_problem.h"
#include "core/visitation/visitation_problem.h"
#include "services/convert/visitation_convert.h"
#include "tests/support/test_support.h"

namespace vigil::visitation::testing {

/// Shipped(name): loads sim/scenarios/visitation-<name>.json through the real conversion.
/// RandomInstance(seed, n, lo, hi): RandomVisitationProblem (core/visitation/random_problem.h).
/// ReplayMargin(p, visits): replays destinations from the start object, from x(0) = r; returns
///   the least slack on arrival over all objects and steps (negative = a deadline was missed).
/// CyclicMargin(p, cycle): for a closed walk from the start object repeated forever, the least
///   r_j minus the time between consecutive visits of j (cyclically); -inf if some j is unvisited.

inline VisitationProblem Shipped(const std::string& name) {
  return convert::LoadVisitationScenario(
             test::SourcePath("sim/scenarios/visitation-" + name + ".json"))
      .problem;
}

inline VisitationProblem RandomInstance(std::uint64_t seed, int n, double lo = 0.6,
                                        double hi = 1.6) {
  return RandomVisitationProblem(seed, n, lo, hi);
}

namespace detail {
inline double Time(const VisitationProblem& p, int a, int b) {
  return (p.objects[static_cast<std::size_t>(a)].position -
          p.objects[static_cast<std::size_t>(b)].position)
             .norm() /
         p.speed;
}
}  // namespace detail

inline double ReplayMargin(const VisitationProblem& p, const std::vector<int>& visits) {
  const int n = p.size();
  std::vector<double> last(static_cast<std::size_t>(n), 0.0);
  double t = 0, margin = std::numeric_limits<double>::infinity();
  int at = p.StartIndex();
  for (int to : visits) {
    if (to == at) return -std::numeric_limits<double>::infinity();
    t += detail::Time(p, at, to);
    for (int j = 0; j < n; ++j) {
      margin = std::min(margin, p.objects[static_cast<std::size_t>(j)].deadline -
                                    (t - last[static_cast<std::size_t>(j)]));
    }
    last[static_cast<std::size_t>(to)] = t;
    at = to;
  }
  return margin;
}

inline double CyclicMargin(const VisitationProblem& p, const std::vector<int>& cycle) {
  const int n = p.size();
  if (cycle.empty() || cycle.back() != p.StartIndex())
    return -std::numeric_limits<double>::infinity();
  std::vector<std::vector<double>> times(static_cast<std::size_t>(n));
  double t = 0;
  int at = p.StartIndex();
  for (int to : cycle) {
    t += detail::Time(p, at, to);
    times[static_cast<std::size_t>(to)].push_back(t);
    at = to;
  }
  const double period = t;
  double margin = std::numeric_limits<double>::infinity();
  for (int j = 0; j < n; ++j) {
    const auto& v = times[static_cast<std::size_t>(j)];
    if (v.empty()) return -std::numeric_limits<double>::infinity();
    const double r = p.objects[static_cast<std::size_t>(j)].deadline;
    margin = std::min(margin, r - (v.front() + period - v.back()));
    for (std::size_t k = 1; k < v.size(); ++k) margin = std::min(margin, r - (v[k] - v[k - 1]));
  }
  return margin;
}

}  // namespace vigil::visitation::testing
