#pragma once
/// \file
/// The pursuit mission's own configuration, which MissionSpec::config holds when
/// `runtime.mission` is "pursuit" (read from the scenario's `pursuit` section by
/// services/convert/mission_configs.cc): the core problem, the planner settings, and the scenario
/// ids of the problem's nodes.

#include <cstdint>
#include <vector>

#include "core/pursuit/pursuit_problem.h"
#include "sim/mission_config.h"
#include "sim/pursuit/pursuit_mission.h"

namespace vigil::sim {

struct PursuitSetup : MissionConfig {
  pursuit::PursuitProblem problem;
  PursuitMissionConfig config;
  /// index -> scenario id of the problem's stationary nodes (the base is node n, id 0).
  std::vector<std::uint32_t> stationary_ids;
};

}  // namespace vigil::sim
