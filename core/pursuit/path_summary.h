#pragma once
/// \file
/// A compact, deterministic summary of the central authority's path belief: the path set S of
/// seed Algorithm 3.6 reduced to its K most probable paths and to the probability that the
/// intruder's path passes each node. It is what the pursuit planner publishes for observers
/// (vigil/PursuitBelief); no decision reads it.

#include <cstddef>
#include <vector>

#include "core/pursuit/intruder_paths.h"

namespace vigil::pursuit {

/// One path of the summary: its nodes from the detection node (road-network node indices) and
/// P(S(a)).
struct RankedPath {
  std::vector<int> nodes;
  double probability = 0.0;

  bool operator==(const RankedPath&) const = default;
};

/// The summary of one path set.
struct PathSummary {
  bool generated = false;       ///< a path set was generated (false: no detection, no paths)
  int origin_node = -1;         ///< the detection the set starts from (s(1) of every path)
  double origin_time = 0.0;     ///< its time t_D
  std::size_t path_count = 0;   ///< |S|
  bool truncated = false;       ///< PathSet::truncated (max_paths, max_roads or the stop fired)
  std::vector<RankedPath> top;  ///< the K most probable paths, most probable first
  /// Per road node: the probability mass of the paths that pass it, each path counted once
  /// however often it passes (the union over a path's occurrences, as (3.48) takes it). The
  /// detection node carries the whole mass of S.
  std::vector<double> node_mass;

  bool operator==(const PathSummary&) const = default;
};

/// Summarises `set` (Algorithm 3.6's output, probabilities P(S(a)) of (3.43)-(3.45) as
/// renormalised there) on a network of `node_count` nodes: the `k` most probable paths, ordered
/// by probability (descending), ties broken by the lexicographically smaller node sequence, then
/// by the earlier path in `set`, so the result never depends on anything but the set; and the
/// per-node pass mass, summed over the paths in the set's order (deterministic). Since the set's
/// probabilities sum to PathSet::Mass() <= 1 (up to rounding), so does `top`, and every
/// node_mass is at most Mass(). O(|S| log k + total path length).
PathSummary SummarizePaths(const PathSet& set, std::size_t k, int node_count);

}  // namespace vigil::pursuit
