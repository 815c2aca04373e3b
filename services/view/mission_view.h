#pragma once
/// \file
/// What the mission view (`vigil view`) shows, built from a run's samples as they come (live from
/// a set, or read back from a recording): the map (base, stationary agents with their deadlines,
/// the pursuit mission's roads), and per step a frame with every agent's position, heading,
/// destination and fuel, each stationary agent's slack against its deadline, the intruder's true
/// position, the pursuit authority's path belief (vigil/PursuitBelief), the event log and the
/// run's metrics so far (sim::MetricsAccumulator, the same the summary of a run uses). Frames are
/// JSON for the page in services/view/web/.

#include <cstdint>
#include <deque>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "sim/envelope.h"
#include "sim/mission_spec.h"
#include "sim/run_metrics.h"

namespace vigil::view {

class MissionView {
 public:
  /// `spec` must outlive the view.
  explicit MissionView(const sim::MissionSpec& spec);

  /// Takes one sample of the run (any topic; samples of a step may come in any order).
  void Add(const sim::Envelope& e);

  /// The static part: {name, mission, variant, step, base, stationary[{id,name,x,y,deadline}],
  /// agents[{id,name,speed,fuel_capacity}], roads[[a,b]...] (node ids, 0 = the base)}.
  nlohmann::json Map() const;
  /// The state after the latest step seen: {step, time, agents[...], stationary[...], truth,
  /// intruder (null or {node, time}: where the intruder last passed, from the world's ground
  /// truth), belief (null or the latest PursuitBelief: {detection_node, detection_time,
  /// paths_time, origin_node, origin_time, path_count, truncated, paths[{nodes, probability}],
  /// node_mass[]}), events[...] (the newest 60, each with its number), metrics{...}, lost[...],
  /// wall_ns}.
  nlohmann::json Frame() const;
  /// The latest step seen (0 before any sample).
  std::uint64_t step() const { return step_; }

 private:
  struct Agent {
    sim::AgentState state;
    double heading = 0.0;  ///< radians, from the last move (or towards the destination)
    bool seen = false;
  };
  const sim::MissionSpec& spec_;
  sim::MetricsAccumulator metrics_;
  std::uint64_t step_ = 0;
  double time_ = 0.0;
  std::int64_t wall_ns_ = 0;
  std::map<std::uint32_t, Agent> agents_;
  std::vector<double> slack_;
  std::vector<std::uint32_t> missed_;  ///< deadlines missed so far, per stationary agent
  std::vector<double> truth_;
  nlohmann::json intruder_;  ///< null or {node, time}
  nlohmann::json belief_;    ///< null or the latest PursuitBelief as Frame() shows it
  std::uint64_t belief_step_ = 0;
  std::deque<nlohmann::json> events_;
  std::uint64_t event_count_ = 0;
  std::vector<std::string> lost_;
};

}  // namespace vigil::view
