#include "sim/visitation/next_destination.h"

#include "core/visitation/next_visit.h"

namespace vigil::sim {

Validation ValidateHeuristic(const std::string& name) {
  if (visitation::ParseHeuristic(name)) return std::nullopt;
  return FieldError{"runtime.heuristic",
                    "edf, mmK or msK with K in 1.." + std::to_string(visitation::kMaxDepth), name};
}

// The §3.1.5 heuristics (core/visitation's DecideNextVisit) from the agent's actual position,
// with teammates' claims excluded.
int NextDestination(const std::string& heuristic, const ChoiceState& s) {
  const auto h = visitation::ParseHeuristic(heuristic);
  if (!h) return -1;
  const auto n = static_cast<Eigen::Index>(s.objects.size());
  visitation::NextVisitQuery q;
  q.slack.resize(n);
  q.deadlines.resize(n);
  q.from_here.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto u = static_cast<std::size_t>(i);
    q.slack[i] = s.slack[u];
    q.deadlines[i] = s.deadlines[u];
    q.from_here[i] = (s.objects[u] - s.position).norm() / s.speed;
  }
  q.travel = DistanceMatrix(s.objects) / s.speed;
  q.current_object = s.current;
  q.excluded = s.excluded;
  const auto d = visitation::DecideNextVisit(q, *h);
  return d.next ? *d.next : -1;
}

}  // namespace vigil::sim
