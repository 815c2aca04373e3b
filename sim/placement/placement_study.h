#pragma once
/// \file
/// The Monte Carlo of the placement schemes (seed §4.6, Tables 4.1-4.3) on the one runner of
/// sim/monte_carlo.h: run r is placement::RunStudyInstance(config, seed, r), so the tally does not
/// depend on how runs are spread over threads (StudyTally::Merge adds integers).

#include <cstdint>

#include "core/placement/study.h"
#include "sim/monte_carlo.h"

namespace vigil::sim {

/// Runs `runs` instances of `config` with master seed `seed` and tallies them. A run takes
/// microseconds: options.chunk of about 64 keeps the threads from contending for the next run.
/// With options.cancel set, the tally holds the runs that finished (tally.runs says how many).
placement::StudyTally RunPlacementStudy(const placement::StudyConfig& config, std::uint64_t seed,
                                        std::uint64_t runs, const MonteCarloOptions& options);

}  // namespace vigil::sim
