#pragma once
/// \file
/// The intruder paths the central authority considers possible (seed Algorithm 3.6) and the
/// interception probabilities computed on them (3.43-3.49).
///
/// Departures from the printed text (docs/seed-notes.md §3.3):
/// - a branch's probability is the Markov conditional P(next | current), not 1/|Gamma| over the
///   neighbours that survive pruning; pruned mass is removed and the surviving paths are
///   renormalised, so the set always carries mass one. This is a truncation of the Markov prior
///   to the paths the empty queries leave possible, not Bayes' rule: a path keeps its whole prior
///   probability when some credible speed (>= mu - 3 sigma) makes it consistent with every empty
///   query, and drops out only when none does. The Bayes posterior would weight each path by the
///   likelihood of the empty queries on it, P(the intruder had not passed the queried nodes by the
///   query times | path) over the speed distribution, and would condition the speed too (the
///   interception model below keeps the prior speed). Both agree only when that likelihood is 0
///   or 1 on every path; issue 16 reports differences of 0.06-0.15 from a Monte Carlo posterior
///   on small cases;
/// - (3.43) is the probability P(D / t_f <= V <= D / t_i) with windows measured from the
///   detection time; (3.46)-(3.49) combine occurrences (a node passed twice, several loitering
///   agents) as the probability of a union of speed intervals, never as a sum, so
///   P_capture <= 1.

#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "core/common/stop_condition.h"
#include "core/pursuit/intruder_model.h"
#include "core/pursuit/road_network.h"

namespace vigil::pursuit {

/// The latest detection the central authority knows: the intruder passed `node` at `time`.
struct Detection {
  int node = -1;
  double time = 0.0;
};

/// A query of stationary agent `node` at `time` that reported no detection after the latest one.
struct EmptyQuery {
  int node = -1;
  double time = 0.0;
};

/// One possible intruder path s from the detection node: s(1) = nodes[0].
struct IntruderPath {
  std::vector<int> nodes;
  std::vector<double> distance;  ///< road distance from nodes[0] to nodes[b] (distance[0] = 0)
  double probability = 0.0;      ///< P(S(a))
};

struct PathSet {
  double origin_time = 0.0;  ///< detection time t_D: windows are measured from it
  std::vector<IntruderPath> paths;
  bool empty_queries_ignored = false;  ///< every branch contradicted the queries (see .cc)
  bool truncated = false;              ///< cut by max_paths or the stop condition
  double Mass() const;
};

struct PathOptions {
  std::size_t max_paths = 200000;  ///< frontier paths are admitted as they are past this
  std::size_t max_roads = 64;      ///< a path this long is admitted as it is (huge horizons)
};

/// Algorithm 3.6 from `detection` up to the absolute time `t_f` (a path is complete once its
/// earliest arrival at its last node, at the maximum credible speed, is >= t_f, or it reaches
/// the base). Branches that an empty query rules out (the intruder would have passed the queried
/// node before the query even at the minimum credible speed) are dropped.
PathSet GeneratePaths(const RoadNetwork& roads, const IntruderModel& model,
                      const Detection& detection, const std::vector<EmptyQuery>& empty_queries,
                      double t_f, const PathOptions& options = {}, const StopCondition& stop = {});

/// Interception probabilities on a path set, indexed by node for speed.
class InterceptionModel {
 public:
  InterceptionModel() = default;
  InterceptionModel(const PathSet& paths, const SpeedDistribution& speed, int node_count);

  bool empty() const { return path_probability_.empty(); }
  /// (3.48): P(the intruder passes `node` in [t_i, t_f] before reaching the base), absolute times.
  double PassProbability(int node, double t_i, double t_f) const;
  /// (3.49): P(the intruder passes some node of `loitered` in [t_i, t_f]): the probability of the
  /// union of the occurrences, at most one.
  double CaptureProbability(const std::vector<int>& loitered, double t_i, double t_f) const;

 private:
  /// Occurrences of one node at one road distance from the detection, over every path through it
  /// (paths share prefixes, so a node is usually reached at few distinct distances).
  struct Group {
    double distance = 0.0;
    double mass = 0.0;       ///< sum of the probabilities of its paths
    std::vector<int> paths;  ///< path indices (a path may appear in several groups)
  };
  double origin_ = 0.0;
  double band_lo_ = 0.0, band_hi_ = 0.0;
  SpeedDistribution speed_;
  std::vector<double> path_probability_;
  std::vector<std::vector<Group>> by_node_;  ///< sorted by distance
  std::vector<char> repeats_;                ///< some path passes this node twice
};

/// Remembers the answers of one InterceptionModel's CaptureProbability by their exact arguments
/// (the loitered nodes in order, t_i and t_f bit for bit), so a planner that evaluates the same
/// step many times (localSearch replays shared prefixes; mobileAgentsAction meets the same
/// arrival times on many branches) pays for each distinct one once. Every answer is the model's
/// own, bit for bit. One memo per thread; it borrows the model, which must outlive its use.
class CaptureMemo {
 public:
  /// Forgets every answer and serves `model` from now on (nullptr: none).
  void Reset(const InterceptionModel* model);
  /// model.CaptureProbability(loitered, t_i, t_f), computed once per distinct argument.
  double CaptureProbability(const std::vector<int>& loitered, double t_i, double t_f);
  const InterceptionModel* model() const { return model_; }

 private:
  static constexpr std::size_t kMaxNodes = 6;  ///< longer loitered lists are not remembered
  struct Key {
    std::uint64_t t_i = 0, t_f = 0;
    std::size_t count = 0;
    std::array<int, kMaxNodes> nodes{};
    bool operator==(const Key&) const = default;
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const;
  };
  const InterceptionModel* model_ = nullptr;
  std::unordered_map<Key, double, KeyHash> answers_;
};

}  // namespace vigil::pursuit
