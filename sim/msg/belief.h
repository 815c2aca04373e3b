#pragma once
/// \file
/// The pursuit authority's path belief (vigil/PursuitBelief): what the central authority of seed
/// §3.3 believes about the intruder, for observers (the view, the recording, MCAP). The planner
/// publishes one every step; nobody in the set decides on it.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace vigil::sim {

/// One possible intruder path: scenario node ids from the detection node on (0 = the base).
struct BeliefPath {
  std::vector<std::int32_t> nodes;
  double probability = 0.0;  ///< P(S(a)) in the path set (seed (3.43)-(3.45), renormalised)

  bool operator==(const BeliefPath&) const = default;
};

/// The authority's latest detection now, and the summary of the last path set the planner
/// generated (it generates one at each decision only, so between decisions the paths are those
/// of the last decision: `paths_time` says when).
struct PursuitBelief {
  std::int32_t detection_node = -1;  ///< latest non-stale detection: scenario id; -1 = none
  double detection_time = 0.0;
  double paths_time = -1.0;       ///< time of the decision that generated the set; -1 = none yet
  std::int32_t origin_node = -1;  ///< the detection that set starts from (-1: no set, no paths)
  double origin_time = 0.0;
  std::uint64_t path_count = 0;  ///< |S|
  bool truncated = false;        ///< S was cut (max_paths, max_roads or the planner's budget)
  /// The most probable paths of S (at most kBeliefPaths), most probable first.
  std::vector<BeliefPath> paths;
  /// Per stationary agent, in scenario order: the mass of the paths of S that pass it.
  std::vector<double> node_mass;

  bool operator==(const PursuitBelief&) const = default;
};

/// The number of paths a PursuitBelief carries at most.
inline constexpr std::size_t kBeliefPaths = 16;

}  // namespace vigil::sim
