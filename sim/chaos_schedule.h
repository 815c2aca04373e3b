#pragma once
/// \file
/// Random fault schedules for `vigil chaos`: 1-3 faults on any participant but the world (a
/// crash, a crash followed by a restart, or a pause), at steps between 10 % and 80 % of the run,
/// drawn from a seeded stream so that run `i` of seed `s` always gets the same schedule. Every
/// schedule passes ValidateFaults (sim/lockstep.h).

#include <cstdint>
#include <vector>

#include "sim/mission_spec.h"

namespace vigil::sim {

/// The schedule of chaos run `run` under master seed `seed` (sorted by step).
std::vector<FaultSpec> RandomFaults(const MissionSpec& spec, std::uint64_t seed, std::uint64_t run);

}  // namespace vigil::sim
