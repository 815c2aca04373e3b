#pragma once
/// \file
/// The mobile object's world of Chapter 4 (§4.1): a weighted digraph G = (N, E, L) whose edges
/// carry the transition probabilities p_ij of an ergodic Markov chain (4.1) and lengths L_ij.
/// "Location" means a node or a directed edge; locations are numbered nodes first (0..n-1), then
/// edges in the order they were given.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/common/field_error.h"
#include "core/common/geometry.h"

namespace vigil::placement {

/// Most nodes a graph may have: the recurrence times (4.61) solve n dense systems of size n - 1.
inline constexpr int kMaxNodes = 200;

/// One directed edge (from -> to) of the graph. Indices are 0-based node indices.
struct GraphEdge {
  int from = 0;
  int to = 0;
  double probability = 0.0;  ///< p_ij > 0 (4.1)
  double length = 0.0;       ///< L_ij > 0; travel time at the object's speed is L_ij / speed
};

/// A location of §4.1: node i (from == to == i) or directed edge (from, to).
struct Location {
  int from = 0;
  int to = 0;
  bool IsNode() const { return from == to; }
};

/// Weighted digraph with the Markov model of the mobile object (4.1).
struct MarkovGraph {
  int num_nodes = 0;
  std::vector<GraphEdge> edges;   ///< in file order; field paths of errors use these indices
  std::vector<Point2> positions;  ///< optional drawing positions (empty or one per node)
  double speed = 1.0;             ///< object speed (the seed's simulations use unit velocity)

  /// Checks the model the seed assumes: 2 <= n <= kMaxNodes, edges between distinct known nodes, no
  /// duplicate edges, 0 < p_ij <= 1, every row of P sums to one (row-stochastic, zero diagonal),
  /// lengths > 0, speed > 0, and the chain irreducible (every node reaches every node), so that the
  /// stationary distribution (4.2) is unique and positive. Field paths: `nodes[i]`, `edges[k].*`.
  Validation Validate() const;

  /// The transition matrix P of (4.1) (n x n, zero diagonal).
  Eigen::MatrixXd TransitionMatrix() const;
  /// Travel times t_ij = L_ij / speed (0 where there is no edge).
  Eigen::MatrixXd TravelTimes() const;
  /// Locations: nodes 0..n-1, then one per edge in `edges` order.
  std::vector<Location> Locations() const;
  /// "node 3" / "edge 1->2" with 1-based node numbers as the seed prints them.
  static std::string LocationName(const Location& l);
};

/// Stationary distribution pi with pi P = pi, sum(pi) = 1 (4.2), solved as a linear system with
/// one balance equation replaced by the normalisation. Requires an irreducible chain.
Eigen::VectorXd StationaryDistribution(const Eigen::MatrixXd& p);

/// Prior probability of each location (4.33): the seed prints rho = 2 pi_i1 pbar_i1,i2, whose sum
/// over all locations is 4. vigil uses rho / 4 = pi_i1 pbar_i1,i2 / 2 (nodes pi_i / 2, edges
/// pi_i p_ij / 2) so that the priors form a distribution, as (4.35) and the proof of Theorem
/// 4.4.4 (4.46) require; ratios are unchanged (see docs/seed-notes.md).
std::vector<double> LocationPriors(const MarkovGraph& g, const Eigen::VectorXd& pi);

/// Expected recurrence times b_i of the nodes (4.57), computed with (4.61) for each node:
/// (I - P^o) s^o = c^o, then b_o = sum_j p_oj (t_oj + s_jo).
Eigen::VectorXd NodeRecurrenceTimes(const MarkovGraph& g);

/// Expected recurrence time of every location: nodes b_i (4.57), edges b_ij = b_i / p_ij (4.62).
/// These are the Pareto-optimal revisit deadlines r = b (4.56).
std::vector<double> LocationRecurrenceTimes(const MarkovGraph& g);

/// Node positions for drawing when the file gives none: classical multidimensional scaling of the
/// symmetrised shortest-edge lengths (exact for the Euclidean lengths of the seed's example data),
/// falling back to a circle when the lengths are not Euclidean enough.
std::vector<Point2> LayoutFromLengths(const MarkovGraph& g);

}  // namespace vigil::placement
