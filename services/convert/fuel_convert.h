#pragma once
/// \file
/// Scenario file <-> fuel core (seed §3.2): `stationary[]` are the objects, `depots[]` the fuel
/// depots (with price), `mobile[0]` the vehicle, section `fuel` (FuelOptions) the search bounds.

#include <string>

#include "core/fuel/fuel_problem.h"
#include "scenario.pb.h"

namespace vigil::convert {

/// A fuel problem read from a scenario, with the scenario-level settings `vigil tours` uses.
struct FuelScenario {
  std::string name;
  fuel::FuelProblem problem;
  fuel::SearchBounds options;  ///< section `fuel`: the options of fuel::Solve
  double time_budget = 0.0;    ///< seconds, 0 = none (fuel.time_budget)
};

/// Converts and validates; throws io::InputError(file, field, expected) on bad input.
/// A missing fuel.max_cycle_length means n + q + 2 visits (0 with fuel.skip_cyclic_search).
FuelScenario FuelScenarioFromProto(const pb::Scenario& scenario, const std::string& file);

/// The search bounds of section `fuel` (time budget aside); throws io::InputError on bad ones.
/// A missing max_cycle_length means n + q + 2 visits (0 with fuel.skip_cyclic_search).
fuel::SearchBounds FuelBoundsFromProto(const pb::Scenario& scenario, const std::string& file);

/// Reads `path` (strict JSON) and converts it.
FuelScenario LoadFuelScenario(const std::string& path);

}  // namespace vigil::convert
