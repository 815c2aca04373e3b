#pragma once
/// \file
/// The one place where the runtime asks the §3.1 heuristics for an agent's next destination.
/// The state is arbitrary (the agent need not be at an object) and objects claimed by teammates are
/// excluded, which is what makes the single-agent heuristics usable by a team (§3.3.1: a
/// stationary agent is visited by a single mobile agent at a time).

#include <string>
#include <vector>

#include "core/common/field_error.h"
#include "core/common/geometry.h"

namespace vigil::sim {

struct ChoiceState {
  Point2 position = Point2::Zero();  ///< where the agent is now
  int current = -1;                  ///< index of the object it is at, -1 if none (3.7: u != p)
  double speed = 1.0;
  std::vector<Point2> objects;    ///< object positions
  std::vector<double> deadlines;  ///< r_i
  std::vector<double> slack;      ///< x_i now
  std::vector<bool> excluded;     ///< claimed by a teammate
};

/// Checks a heuristic name (scenario `runtime.heuristic`): edf, mmK, msK (core/visitation).
Validation ValidateHeuristic(const std::string& name);

/// Index of the next object, or -1 when every candidate is excluded.
int NextDestination(const std::string& heuristic, const ChoiceState& state);

}  // namespace vigil::sim
