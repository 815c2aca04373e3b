#pragma once
/// \file
/// Scenario file (idl/proto/scenario.proto) -> persistent visitation problem (core/visitation).
/// The objects are `stationary[]` (position, deadline), the agent is `mobile[0]` (speed,
/// start_stationary); `visitation` holds the defaults of `vigil visit`. Every error is an
/// io::InputError naming the file, the field and what was expected.

#include <string>

#include "core/visitation/heuristic.h"
#include "core/visitation/visitation_problem.h"

namespace vigil::pb {
class Scenario;
}

namespace vigil::convert {

struct VisitationScenario {
  std::string name;  ///< Scenario name (or the file's stem when empty).
  visitation::VisitationProblem problem;
  visitation::Heuristic heuristic;  ///< visitation.heuristic (default mm2).
  double horizon = 0;               ///< visitation.horizon (0 = the solver's default).
  double exact_time_limit = 0;      ///< visitation.exact_time_limit in seconds (0 = none).
};

/// Converts and validates; throws io::InputError(file, field, expected...) on bad input.
VisitationScenario ToVisitationScenario(const pb::Scenario& scenario, const std::string& file);

/// Reads `path` strictly (unknown fields and wrong types are errors) and converts it.
VisitationScenario LoadVisitationScenario(const std::string& path);

}  // namespace vigil::convert
