#pragma once
/// \file
/// The scenario -> MissionConfig readers, one per mission: the only place in services/ that knows
/// which mission reads which part of the scenario schema. Adding a mission adds its reader and one
/// line to the table in mission_configs.cc (next to the line in sim/mission.cc that registers the
/// mission itself; a test checks that both tables name the same missions).

#include <string>
#include <vector>

#include "scenario.pb.h"
#include "sim/mission_spec.h"

namespace vigil::convert {

/// Reads the configuration of the mission `spec->runtime.mission` from `scenario` into
/// `spec->config`; a reader may also set the mission's defaults for shared fields (the pursuit
/// mission's time comes from its problem unless `runtime.mission_time` is given). Throws
/// io::InputError(source, field, expected) on bad input.
using MissionConfigReader = void (*)(const pb::Scenario& scenario, const std::string& source,
                                     sim::MissionSpec* spec);

struct MissionConfigEntry {
  const char* mission;       ///< as sim::Mission::Name()
  MissionConfigReader read;  ///< nullptr: the mission has no configuration of its own
};

/// The table, in sim::MissionNames() order.
const std::vector<MissionConfigEntry>& MissionConfigReaders();

/// Runs the reader of `spec->runtime.mission` (nothing when it has none or is unknown: the caller
/// reports an unknown mission).
void ReadMissionConfig(const pb::Scenario& scenario, const std::string& source,
                       sim::MissionSpec* spec);

}  // namespace vigil::convert
