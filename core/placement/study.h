#pragma once
/// \file
/// The Monte Carlo comparison of the three placement schemes (§4.6): random instances as in
/// §4.6.1 (complete digraph on n nodes, p_ij ~ U(0,1) scaled so that each *row* sums to one,
/// edge lengths ~ U(0,15), sensor variances and the object's w̄, σ_w² ~ U(0,100)), each placed
/// exhaustively by Fisher information, misclassification and penalty; placements compared as
/// identical / similar / distinct (Tables 4.1, 4.2); and a roaming object simulated over the
/// graph to measure each configuration's false-alarm rate, missed-detection rate and mean
/// detection age (Table 4.3). Run `run` of a study draws everything from MakeRng(seed, run), so a
/// study's result does not depend on how runs are spread over threads.

#include <array>
#include <cstdint>
#include <vector>

#include "core/common/rng.h"
#include "core/placement/objective.h"

namespace vigil::placement {

struct StudyConfig {
  int nodes = 3;
  int agents = 1;
  Estimator estimator = Estimator::kMle;
  int walk_steps = 1000;  ///< steps of the roaming object (Table 4.3); 0 = no walk
};

/// How two placements compare (§4.6): identical = same agent at the same location for every
/// agent; similar = the same set of covered locations, by a different combination of agents;
/// distinct = neither.
enum class Relation { kIdentical = 0, kSimilar = 1, kDistinct = 2 };
Relation Compare(const std::vector<int>& a, const std::vector<int>& b);

/// Metrics of one configuration over the roaming object's walk (§4.6.2).
struct WalkMetrics {
  double false_alarm_rate = 0.0;  ///< false alarms / (steps x covered locations without the object)
  double miss_rate = 0.0;         ///< missed detections / object passages at covered locations
  double mean_age = 0.0;          ///< mean time from a detection to the next revisit of its agent
  std::uint64_t absent = 0, false_alarms = 0;  ///< the counts behind the two rates
  std::uint64_t passages = 0, misses = 0, detections = 0;
};

/// The walk of Table 4.3 for one placement of `ev`'s problem: `steps` steps of the roaming object
/// (drawn from MakeRng(seed, 0)), each covered location classifying every step with its
/// combined sensor's error rates (common random numbers from `seed`). What `vigil place --walk`
/// prints; the sensing mission's rates agree with it (docs/sensing.md).
WalkMetrics WalkPlacement(const PlacementEvaluator& ev, const std::vector<int>& placement,
                          int steps, std::uint64_t seed);

/// Which scheme achieved the minimum of a metric: F, M, P alone, all three equal, or two tied.
enum class Winner { kFisher = 0, kMisclassification = 1, kPenalty = 2, kAllEqual = 3, kOther = 4 };
Winner MinimumOf(const std::array<double, 3>& values);

struct StudyRun {
  std::array<std::vector<int>, 3> placement;  ///< Fisher, misclassification, penalty
  Relation all = Relation::kDistinct;         ///< the three together (Table 4.1)
  std::array<Relation, 3> pair{};             ///< F-M, F-P, M-P (Table 4.2)
  std::array<WalkMetrics, 3> walk{};          ///< per scheme (Table 4.3), when walked
  std::array<Winner, 3> winner{};             ///< false alarms, misses, age
};

/// A random instance of §4.6.1 (objective left at Fisher: the three schemes share every datum).
PlacementProblem RandomStudyProblem(const StudyConfig& config, Rng& rng);

/// One run of the study: instance `run` of master seed `seed`.
StudyRun RunStudyInstance(const StudyConfig& config, std::uint64_t seed, std::uint64_t run);

/// Counts over many runs; Merge() is exact (integers), so the totals do not depend on threading.
struct StudyTally {
  std::uint64_t runs = 0;
  std::array<std::uint64_t, 3> all{};                    ///< by Relation
  std::array<std::array<std::uint64_t, 3>, 3> pair{};    ///< [pair][Relation]
  std::array<std::array<std::uint64_t, 5>, 3> winner{};  ///< [metric][Winner]
  void Add(const StudyRun& r);
  void Merge(const StudyTally& o);
};

/// Proportion with its 95 % normal-approximation confidence half-width, 1.96 sqrt(p(1-p)/N).
struct Proportion {
  double p = 0.0;
  double half_width = 0.0;
};
Proportion ProportionOf(std::uint64_t count, std::uint64_t total);

}  // namespace vigil::placement
