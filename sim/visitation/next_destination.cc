#include "sim/visitation/next_destination.h"

#include <limits>

namespace vigil::sim {

std::vector<std::string> HeuristicNames() { return {"edf"}; }

Validation ValidateHeuristic(const std::string& name) {
  for (const auto& h : HeuristicNames())
    if (h == name) return std::nullopt;
  return FieldError{"runtime.heuristic", "one of: edf", name};
}

// Earliest deadline first (3.11) over the objects not claimed by teammates and not the current one
// (3.7). Ties go to the lower index, so the choice is deterministic.
// TODO(visit API): switch to core/visitation's decision call once it is on main.
int NextDestination(const std::string& /*heuristic*/, const ChoiceState& s) {
  int best = -1;
  double best_slack = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < s.slack.size(); ++i) {
    if (s.excluded[i] || static_cast<int>(i) == s.current) continue;
    if (s.slack[i] < best_slack) best = static_cast<int>(i), best_slack = s.slack[i];
  }
  return best;
}

}  // namespace vigil::sim
