#include "sim/placement/placement_study.h"

#include <algorithm>
#include <vector>

namespace vigil::sim {

placement::StudyTally RunPlacementStudy(const placement::StudyConfig& config, std::uint64_t seed,
                                        std::uint64_t runs, const MonteCarloOptions& options) {
  std::vector<placement::StudyTally> part(static_cast<std::size_t>(std::max(1, options.threads)));
  ParallelFor(static_cast<std::size_t>(runs), options, [&](std::size_t run, int worker) {
    part[static_cast<std::size_t>(worker)].Add(placement::RunStudyInstance(config, seed, run));
  });
  placement::StudyTally total;
  for (const auto& p : part) total.Merge(p);
  return total;
}

}  // namespace vigil::sim
