#pragma once
/// \file
/// Scenario file (pb::Scenario with its `pursuit` section) <-> the core's PursuitProblem.
/// Every error is an io::InputError naming the file, the field (scenario names) and what was
/// expected; the converted problem has passed PursuitProblem::Validate().

#include <cstdint>
#include <string>
#include <vector>

#include "core/pursuit/pursuit_problem.h"
#include "scenario.pb.h"

namespace vigil::convert {

struct PursuitScenario {
  std::string name;
  std::uint64_t seed = 0;
  pursuit::PursuitProblem problem;
  pursuit::PlannerKind planner = pursuit::PlannerKind::kAction;
  std::uint64_t planner_work_limit = 0;
  double planner_time_limit = 0.0;
  std::vector<std::uint32_t> stationary_ids;  ///< node index -> scenario id (base: 0)
};

/// Converts and validates; `file` names the source in errors.
PursuitScenario PursuitFromScenario(const pb::Scenario& scenario, const std::string& file);
/// Reads the JSON file strictly and converts it.
PursuitScenario LoadPursuitScenario(const std::string& path);

/// The default loiter dwell: half the intruder's mean time to drive the mean road.
double DefaultLoiterDwell(const pursuit::RoadNetwork& roads, double intruder_speed_mean);

}  // namespace vigil::convert
