#pragma once
/// \file
/// The tours mission's own configuration (scenario `runtime.plan`, `runtime.heuristic`,
/// `runtime.fuel_reserve` and the `fuel` section's search bounds; read by
/// services/convert/mission_configs.cc). It extends the visitation-team configuration, whose
/// coordinator flies the online plan.

#include <string>

#include "core/fuel/fuel_problem.h"
#include "sim/visitation/visitation_config.h"

namespace vigil::sim {

struct ToursConfig : VisitationConfig {
  /// "online": the §3.1 heuristic with a fuel guard that knows the depots (VisitationCoordinator);
  /// "tours": the minimum cost-rate periodic schedule of §3.2 (`vigil tours`), flown as routes.
  std::string plan = "online";
  /// Bounds of the schedule search (the scenario's `fuel` section; its time budget is not used,
  /// so that every process that solves finds the same schedule).
  fuel::SearchBounds bounds;

  /// The configuration `spec` carries, or the defaults when it carries none.
  static const ToursConfig& Of(const MissionSpec& spec);
};

}  // namespace vigil::sim
