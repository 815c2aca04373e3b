#pragma once
/// \file
/// The placement problem of §4.2-4.3 and its three objectives for g stationary agents with their
/// own sensor variances, colocation allowed (colocated agents are fused into one combined sensor,
/// fusion.h):
///   - Fisher information (4.31)-(4.34), maximised: Σ over covered locations ρ_l / σ²_l, with σ²_l
///     the variance of the combined sensor at l;
///   - probability of misclassification (4.35)-(4.38), minimised: Σ over all locations, with the
///     optimal threshold (4.36) at covered ones and ρ_l at uncovered ones;
///   - penalty incurred (4.39)-(4.42), minimised (with the corrections in docs/seed-notes.md).
/// All three are exposed as one cost to minimise (the Fisher cost is minus the information), so
/// the solvers (solver.h) are objective-agnostic.

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/common/field_error.h"
#include "core/placement/fusion.h"
#include "core/placement/markov_chain.h"

namespace vigil::placement {

enum class Objective { kFisher, kMisclassification, kPenalty };

/// "fisher", "misclassification", "penalty".
std::string ObjectiveName(Objective o);
/// "mle", "map".
std::string EstimatorName(Estimator e);

/// Most agents a problem may have (agent subsets are bit masks).
inline constexpr int kMaxAgents = 16;

struct PlacementProblem {
  MarkovGraph graph;
  std::vector<double> variances;  ///< σ_j² of agent j (4.4), > 0
  /// Optional g x g covariance R of the agents' sensors (symmetric positive definite, diagonal =
  /// `variances`); empty means independent sensors. Only colocated sensors are fused with it.
  Eigen::MatrixXd covariance;
  Estimator estimator = Estimator::kMle;
  Objective objective = Objective::kFisher;
  double object_mean = 1.0;      ///< w̄ > 0 (§4.1.2.1: w̄ > 0 without loss of generality)
  double object_variance = 1.0;  ///< σ_w² > 0, used by the MAP estimator
  bool allow_colocation = true;  ///< the seed's problem allows it; false for Props 4.4.1/4.4.2
  /// Costs within tie_tolerance * max(1, |cost|) of each other are equal (ties).
  double tie_tolerance = 1e-12;

  int NumAgents() const { return static_cast<int>(variances.size()); }
  /// Field paths: the graph's (`nodes[i]`, `edges[k].*`), `agent_variances[j]`, `covariance`,
  /// `object.mean`, `object.variance`.
  Validation Validate() const;
};

/// Optimal threshold β of (4.36) for prior ρ, signal w and combined variance σ².
double OptimalThreshold(double rho, double w, double var);
/// P(missed detection) = P(q < β - w) and P(false alarm) = P(q ≥ β) at the optimal threshold.
struct ErrorRates {
  double miss = 0.0;
  double false_alarm = 0.0;
};
ErrorRates ClassifierErrors(double rho, double w, double var);
/// Probability of misclassification (4.35) at the optimal threshold (4.36).
double MisclassificationProbability(double rho, double w, double var);

/// Precomputed model of one problem: priors, stationary distribution, combined-sensor variances
/// per subset of agents, and the cost of a placement. A placement is `assignment[j]` = location
/// index of agent j (-1 = not placed, used by the greedy solver).
class PlacementEvaluator {
 public:
  /// `problem` must have passed Validate().
  explicit PlacementEvaluator(const PlacementProblem& problem);
  /// The same model as `model` under another objective: what does not depend on the objective
  /// (stationary distribution, priors, fused variances, classifier errors) is copied, not
  /// recomputed (the Monte Carlo study places every instance under all three objectives).
  PlacementEvaluator(const PlacementEvaluator& model, Objective objective);

  int num_agents() const { return g_; }
  int num_locations() const { return m_; }
  const PlacementProblem& problem() const { return problem_; }
  const std::vector<Location>& locations() const { return locations_; }
  const std::vector<double>& priors() const { return rho_; }
  const Eigen::VectorXd& stationary() const { return pi_; }

  /// The cost to minimise: -(4.34), (4.38) or (4.42).
  double Cost(std::span<const int> assignment) const;
  /// The objective's own value from a cost (Fisher information is -cost, the others are cost).
  double ValueOfCost(double cost) const;
  /// True when a and b are equal within the problem's tie tolerance.
  bool Tied(double a, double b) const;

  /// Fisher information Σ over covered locations ρ_l / σ²_l (4.34) of a placement, whatever the
  /// objective: the first tie-break between placements of equal cost (solver.h).
  double Information(std::span<const int> assignment) const;

  /// Variance of the combined sensor of the agents in `mask` (fusion.h, by the estimator).
  double CombinedVariance(std::uint32_t mask) const;
  /// Classifier errors at location l for the agents in `mask` (threshold (4.36) with ρ_l).
  ErrorRates Errors(int l, std::uint32_t mask) const;
  /// Per-location masks of a placement: (location, agents there) for each covered location,
  /// ordered by location index.
  std::vector<std::pair<int, std::uint32_t>> Covered(std::span<const int> assignment) const;

  /// A lower bound on the change of Cost() when `agent` is added at any location to any placement
  /// of other agents (the step of Incremental::Add): the exhaustive search's bound for the agents
  /// not yet placed (solver.cc). Cost is base + Σ of per-location changes (4.34)/(4.38), and for
  /// (4.42) each step changes one location's term and its source node's, linearly in the node's
  /// covered out-weight, so the minimum over masks and that weight's range [0, T_i] is a bound.
  double MinMarginal(int agent) const;

  /// Running cost of a placement built one agent at a time (the exhaustive search's inner loop:
  /// O(1) per step instead of Cost()'s O(g^2)). Sums drift by rounding; callers re-check
  /// candidates with Cost().
  class Incremental {
   public:
    explicit Incremental(const PlacementEvaluator& ev);
    void Add(int agent, int l);     ///< puts `agent` at location l
    void Remove(int agent, int l);  ///< undoes Add(agent, l)
    double cost() const { return cost_; }
    /// cost() after Add(agent, l), without changing anything: the same sum, bit for bit, so the
    /// exhaustive search's last agent is scanned without an Add/Remove pair per placement.
    double CostWith(int agent, int l) const {
      if (!penalty_) {  // only l's own term changes: inline, the search's innermost step
        const std::uint32_t mask = mask_[static_cast<std::size_t>(l)];
        return cost_ + (ev_.Term(l, mask | (1u << agent)) - (mask ? ev_.Term(l, mask) : 0.0));
      }
      return PenaltyCostWith(agent, l);
    }

   private:
    double PenaltyCostWith(int agent, int l) const;
    double Local(int l) const;  ///< the cost of the units that location l changes
    /// Local(l) with masks `mask` at l and `node_mask` at its source node, and `covered_out` as
    /// that node's covered out-weight.
    double LocalOf(int l, std::uint32_t mask, std::uint32_t node_mask, double covered_out) const;
    const PlacementEvaluator& ev_;
    std::vector<std::uint32_t> mask_;  ///< agents at each location
    std::vector<double> covered_out_;  ///< per node: Σ p_ij L_ij over its covered out-edges
    double cost_ = 0.0;
    bool penalty_ = false;  ///< the objective is the penalty (4.42)
  };

 private:
  /// Objective term of a covered location.
  double Term(int l, std::uint32_t mask) const {
    if (!term_.empty()) return term_[(static_cast<std::size_t>(l) << g_) + mask];
    return ComputeTerm(l, mask);
  }
  double ComputeTerm(int l, std::uint32_t mask) const;
  /// base_ and term_ for problem_.objective (and errors_, when that objective uses them).
  void SetUpObjective();
  bool Tabulated() const;  ///< m 2^g small enough for the tables

  PlacementProblem problem_;
  int g_ = 0, m_ = 0, n_ = 0;
  std::vector<Location> locations_;
  std::vector<double> rho_;
  Eigen::VectorXd pi_;
  std::vector<double> var_;          ///< by mask
  std::vector<double> term_;         ///< by l * 2^g + mask, when small enough; else empty
  std::vector<ErrorRates> errors_;   ///< Errors() by l * 2^g + mask, when tabulated and used
  std::vector<double> out_weight_;   ///< T_i = Σ_j p_ij L_ij (node penalty, all edges uncovered)
  std::vector<double> edge_weight_;  ///< p_ij L_ij per edge location
  double base_ = 0.0;                ///< cost with no agent placed
};

}  // namespace vigil::placement
