#pragma once
/// \file
/// The visitation-team mission's own configuration (scenario `runtime.heuristic` and
/// `runtime.fuel_reserve`, read by services/convert/mission_configs.cc). A MissionSpec without one
/// flies with these defaults.

#include <string>

#include "sim/mission_config.h"
#include "sim/mission_spec.h"

namespace vigil::sim {

struct VisitationConfig : virtual MissionConfig {
  /// Next-destination heuristic of §3.1.5: edf, mmK or msK (sim/visitation/next_destination.h).
  std::string heuristic = "edf";
  /// Fuel an agent keeps beyond the way to its choice and back to the base (§3.3.1 refuelling).
  double fuel_reserve = 0.0;

  /// The configuration `spec` carries, or the defaults when it carries none.
  static const VisitationConfig& Of(const MissionSpec& spec);
};

}  // namespace vigil::sim
