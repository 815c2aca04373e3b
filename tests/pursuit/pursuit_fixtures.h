#pragma once
// Small hand-made pursuit problems shared by the tests of tests/pursuit/.
#include "core/pursuit/pursuit_problem.h"

namespace vigil::pursuit::testing {

/// A line of stationary agents 0 - 1 - 2 at x = 10, 20, 30 and the base (node 3) at x = 0,
/// joined to node 0: base - 0 - 1 - 2. Roads of length 10.
inline RoadNetwork LineRoads() {
  RoadNetwork r({Point2(10, 0), Point2(20, 0), Point2(30, 0), Point2(0, 0)});
  r.AddRoad(3, 0);
  r.AddRoad(0, 1);
  r.AddRoad(1, 2);
  r.Finalize();
  return r;
}

/// A square 0 - 1 - 2 - 3 - 0 of side 10 with the base (node 4) joined to node 0.
inline RoadNetwork SquareRoads() {
  RoadNetwork r({Point2(10, 0), Point2(20, 0), Point2(20, 10), Point2(10, 10), Point2(0, 0)});
  r.AddRoad(0, 1);
  r.AddRoad(1, 2);
  r.AddRoad(2, 3);
  r.AddRoad(3, 0);
  r.AddRoad(4, 0);
  r.Finalize();
  return r;
}

inline PursuitProblem SmallProblem(RoadNetwork roads, int agents, double speed = 20.0) {
  PursuitProblem p;
  p.roads = std::move(roads);
  p.deadlines.assign(static_cast<std::size_t>(p.roads.stationary_count()), 5.0);
  for (int j = 0; j < agents; ++j) p.agents.push_back({speed, 0.0, 0.0, 0.0, -1});
  p.intruder = IntruderModel::Uniform(p.roads, SpeedDistribution(10.0, 1.0));
  p.mission_time = 10.0;
  p.search_depth = 1.0;
  p.beta = 10.0;
  p.gamma = 1.0;
  p.loiter_dwell = 0.5;
  p.stale_time = 2.0;
  return p;
}

}  // namespace vigil::pursuit::testing
