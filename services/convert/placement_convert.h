#pragma once
/// \file
/// Conversions of the placement family: the GRAPH.json input of `vigil place`
/// (idl/proto/placement.proto) to the core's PlacementProblem, and a placement with its revisit
/// deadlines to a vigil scenario (idl/proto/scenario.proto) for the pursuit and runtime tools.

#include <cstdint>
#include <string>
#include <vector>

#include "core/placement/objective.h"
#include "placement.pb.h"
#include "scenario.pb.h"

namespace vigil::convert {

/// Reads GRAPH.json strictly (unknown fields, wrong types: io::InputError naming file and field).
pb::PlacementGraph LoadPlacementGraph(const std::string& path);

/// The core problem with the names the tool prints.
struct PlacementInput {
  placement::PlacementProblem problem;
  std::vector<std::uint32_t> node_ids;   ///< file id of each node index
  std::vector<std::string> node_names;   ///< file name or "node <id>"
  std::vector<std::string> agent_names;  ///< file names or A, B, C, ...
  std::string name;
};

/// Builds and validates the problem: node ids to indices, `normalize`d weights, Euclidean lengths
/// for `length: 0`, a layout when no node has a position, `variances` (when non-empty) instead of
/// the file's agent_variances. Throws io::InputError(source, field, expected) on bad input.
PlacementInput ToPlacementInput(const pb::PlacementGraph& graph, const std::string& source,
                                const std::vector<double>& variances,
                                placement::Estimator estimator, placement::Objective objective);

/// Location name with the file's node ids: "node 3", "edge 1->2".
std::string LocationLabel(const PlacementInput& in, const placement::Location& l);

/// A scenario for the pursuit and runtime tools. Every graph node becomes a `stationary` entry
/// with the node's id (the road-network nodes of §3.3 are stationary agents); a node that holds
/// agents gets their revisit deadline r = b_i (4.56-4.57), a node without agents is a `junction`
/// (deadline 0). Agents on an edge become one more entry at the edge's midpoint, with deadline
/// b_ij (4.62), that splits the edge's road in two. Roads are the graph's edges (one-way).
/// Colocated agents are one entry (they are one combined sensor, §4.1.2). The chain (4.1) goes in
/// the `pursuit` section as the intruder's model: `initial` = the stationary distribution over the
/// graph's nodes, `transitions` = p_ij on each edge's road (a split edge: p_ij to its midpoint,
/// 1 from there); the other pursuit fields are left to a template. The `sensing` section holds the
/// same chain, one site per covered location (its agents' variances, its prior (4.33)) and the
/// object and estimator (docs/sensing.md).
pb::Scenario ToScenario(const PlacementInput& in, const std::vector<int>& assignment,
                        const std::vector<double>& recurrence_times);

/// `placed` (from ToScenario) inside `tmpl`: the template's seed, mobile agents, depots and
/// capability sections (runtime, visitation, fuel, pursuit) with the placement's stationary agents
/// and roads, so that the result is a whole mission (`vigil place --template`). A pursuit template
/// gets the placement's chain as its intruder model and a road from its base to the nearest node.
pb::Scenario MergeIntoTemplate(const pb::Scenario& placed, const pb::Scenario& tmpl);

}  // namespace vigil::convert
