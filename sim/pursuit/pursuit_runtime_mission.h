#pragma once
/// \file
/// The pursuit mission of seed §3.3 (Algorithm 3.5) on the runtime's components, so the same
/// process set (in one process or over DDS) flies it with no algorithm change:
///  - ground truth (world): the intruders (core IntruderTruth), advanced every step to the time of
///    the agent states the world consumed; an agent at a stationary agent's node hovers above it
///    and captures an intruder that passes (the seed's loiter); every pass goes into
///    `WorldState.truth` as (stationary id, time) pairs, and enter/pass/capture/loss become
///    MissionEvents ("intruder enter" ..., value = intruder number, node 0 = the base);
///  - sensor model: a stationary agent logs the passes at its own node; it answers a query with
///    them (the runtime's SensorReport);
///  - coordinator: the authority and planner of sim::PursuitCoordinator, fed only with the
///    relayed answers and the capturing agent's report (the world's capture event, which names
///    the agent); in vigil-planner (central), or replicated in every agent (decentralized, and
///    after the planner's loss), each replica deciding for the team and its agent keeping its
///    own command (sim/coordinator.h).
/// Differences from the event-driven loop of sim/pursuit/pursuit_mission.h (docs/pursuit.md,
/// "On the runtime"): time advances in fixed steps, so arrivals, passes and captures are seen at
/// step resolution; an agent waits above the stationary agent it reached until the answer to its
/// query is relayed, and a loiter without a capture counts as an empty query at its end.

#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "sim/mission.h"
#include "sim/pursuit/pursuit_mission.h"
#include "sim/pursuit/pursuit_setup.h"

namespace vigil::sim {

class PursuitRuntimeMission : public Mission {
 public:
  std::string Name() const override { return "pursuit"; }
  std::unique_ptr<Coordinator> MakeCoordinator(const MissionSpec& spec) const override;
  std::unique_ptr<GroundTruth> MakeGroundTruth(const MissionSpec& spec) const override;
  std::unique_ptr<SensorModel> MakeSensorModel(const MissionSpec& spec,
                                               std::uint32_t stationary) const override;
  /// Needs the scenario's `pursuit` section (MissionSpec::config holding a PursuitSetup) and the
  /// same stationary agents as the problem.
  Validation Validate(const MissionSpec& spec) const override;
};

/// The authority and planner on the runtime's knowledge (exposed for tests).
class PursuitRuntimeCoordinator : public Coordinator {
 public:
  explicit PursuitRuntimeCoordinator(const MissionSpec& spec);
  void Observe(const Knowledge& k) override;
  std::vector<AgentCommand> Decide(const Knowledge& k,
                                   const std::vector<std::uint32_t>& deciding) override;
  int decisions() const { return coordinator_.decisions(); }
  /// A replica in an agent (the decentralized variant, or after the planner's loss) learns from
  /// the relayed answers and the world's capture events, as the planner does.
  std::vector<Topic> Learns() const override {
    return {Topic::kSensorReport, Topic::kMissionEvent};
  }
  /// Decide keeps the loiters it orders and the planner's memory.
  bool DecideChangesState() const override { return true; }
  /// PursuitBelief, every step.
  std::vector<Topic> Publications() const override { return {Topic::kPursuitBelief}; }
  /// The authority's latest detection and the summary of the last path set a decision generated
  /// (kBeliefPaths most probable paths, the pass mass of every stationary agent): no second path
  /// generation, so between decisions the paths are the last decision's.
  void Report(const Knowledge& k, Outbox& out) override;
  /// The belief Report publishes now.
  PursuitBelief Belief() const;

 private:
  int NodeOf(std::int32_t id) const;  ///< scenario node id -> problem node
  std::int32_t IdOf(int node) const;  ///< problem node -> scenario node id
  const MissionSpec& spec_;
  const PursuitSetup& setup_;
  PursuitCoordinator coordinator_;
  std::vector<std::optional<double>> latest_;  ///< per node: latest detection relayed
  std::vector<double> answered_;               ///< per node: time of the last relayed query
  struct Loiter {
    double until = 0.0;
    int node = -1;
  };
  std::map<std::uint32_t, Loiter> loiters_;  ///< agents loitering, by id
};

}  // namespace vigil::sim
