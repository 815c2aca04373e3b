#pragma once
/// \file
/// The stationary entries of a scenario that carry a sensor. `vigil place --write-scenario` also
/// writes road-network junctions (`junction: true`, no sensor, no deadline); capabilities that plan
/// visits to sensors skip them, and report field errors with the index the entry has in the file.

#include <cstddef>
#include <vector>

#include "core/common/field_error.h"
#include "scenario.pb.h"

namespace vigil::convert {

struct SensorEntry {
  const pb::StationaryAgent* agent;
  std::size_t file_index;  ///< index in the file's `stationary` list
};

/// The non-junction entries of `scenario.stationary`, in file order.
std::vector<SensorEntry> SensorEntries(const pb::Scenario& scenario);

/// Rewrites a leading `stationary[k]` of a core FieldError (k = index among sensor entries) to the
/// index in the file, so the message points at the line a user edits.
FieldError ToFileIndex(FieldError error, const std::vector<SensorEntry>& entries);

}  // namespace vigil::convert
