#pragma once
/// \file
/// The road network G(N, E) of seed §3.3.1: nodes are the n stationary agents (indices 0..n-1,
/// the seed's 1..n), the base (index n, the seed's n+1) and then any junctions (indices n+1..):
/// road nodes where no sensor stands (a placement of Chapter 4 leaves graph nodes uncovered). The
/// intruder moves along roads through every node; mobile agents fly straight lines between the
/// stationary agents and the base (Euclidean distances) and never visit a junction.

#include <vector>

#include "core/common/field_error.h"
#include "core/common/geometry.h"

namespace vigil::pursuit {

/// One directed road arc out of a node.
struct RoadArc {
  int to = 0;
  double length = 0.0;  ///< d_{i,j} > 0
};

class RoadNetwork {
 public:
  RoadNetwork() = default;
  /// `positions` holds the n stationary agents, the base, then `junctions` junctions.
  explicit RoadNetwork(std::vector<Point2> positions, int junctions = 0);

  /// Adds a road between `a` and `b` (both directions unless `one_way`); `length` <= 0 means the
  /// Euclidean distance between the endpoints.
  void AddRoad(int a, int b, double length = 0.0, bool one_way = false);

  int node_count() const { return static_cast<int>(positions_.size()); }
  /// Number of stationary agents n (the base is node n).
  int stationary_count() const { return base_; }
  int base() const { return base_; }
  bool IsBase(int node) const { return node == base(); }
  /// Junctions: the nodes after the base.
  int junction_count() const { return node_count() - base_ - 1; }
  bool IsJunction(int node) const { return node > base_; }
  const std::vector<Point2>& positions() const { return positions_; }
  const std::vector<RoadArc>& Arcs(int node) const { return arcs_[static_cast<std::size_t>(node)]; }
  /// Road length of arc a->b, or a negative number when there is no such road.
  double RoadLength(int a, int b) const;
  /// Straight-line distance (flight distance of a mobile agent).
  double Flight(int a, int b) const { return flight_(a, b); }
  /// Shortest road distance between nodes (infinity when unreachable).
  double RoadDistance(int a, int b) const { return road_dist_(a, b); }
  /// Mean length of the roads (each undirected road counted once per direction).
  double MeanRoadLength() const;

  /// Recomputes shortest road distances; call after the last AddRoad (done by Validate too).
  void Finalize();

  /// Every stationary agent and junction has an outgoing road and reaches the base by road.
  /// Field paths use the scenario names (`roads`).
  Validation Validate() const;

 private:
  std::vector<Point2> positions_;
  int base_ = -1;
  std::vector<std::vector<RoadArc>> arcs_;
  Eigen::MatrixXd flight_;
  Eigen::MatrixXd road_dist_;
};

/// Edges (i < j) of the Gabriel graph of `points`: i-j is an edge when no other point lies in
/// the closed disc whose diameter is the segment i-j. It is planar, connected and contains the
/// Euclidean minimum spanning tree; vigil uses it to rebuild the seed's lost road maps.
std::vector<std::pair<int, int>> GabrielGraph(const std::vector<Point2>& points);

}  // namespace vigil::pursuit
