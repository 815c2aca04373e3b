#pragma once
/// \file
/// Scenario (Protobuf) -> the runtime's MissionSpec, with the defaults of RuntimeOptions applied,
/// validated (InputError naming the scenario's field on bad input).

#include <string>

#include "scenario.pb.h"
#include "sim/mission_spec.h"

namespace vigil::convert {

/// Builds and validates; throws io::InputError(source, field, expected) on bad input.
sim::MissionSpec ToMissionSpec(const pb::Scenario& scenario, const std::string& source);

/// Reads a scenario file (strict JSON) into a validated MissionSpec; `json_out` (optional) gets the
/// file's text, for recordings.
sim::MissionSpec LoadMissionSpec(const std::string& path, std::string* json_out = nullptr);

}  // namespace vigil::convert
