#pragma once
/// \file
/// The extension point for missions. A mission says what the world simulates as ground truth, what
/// the sensors report, and which Coordinator decides for the agents. The runtime (world, sensors,
/// agents, planner, logger, lock-step, transports, recording) is the same for every mission.
///
/// Adding a mission (docs/development.md, "Add a mission"): in its own folder sim/<mission>/,
/// implement Mission and, when it needs settings of its own, a MissionConfig struct
/// (sim/mission_config.h); give those settings a section of the scenario schema
/// (idl/proto/scenario.proto); add one line to Missions() in sim/mission.cc and one reader line to
/// services/convert/mission_configs.cc; name it in the scenario's `runtime.mission`.

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "sim/component.h"
#include "sim/coordinator.h"
#include "sim/mission_spec.h"

namespace vigil::sim {

/// Ground truth the world simulates besides the agents (e.g. an intruder). Runs inside the world
/// each step, after the world consumed the agents' states; fills `state.truth` and may publish
/// events.
class GroundTruth {
 public:
  virtual ~GroundTruth() = default;
  virtual void Step(const StepContext& ctx, std::span<const Envelope> inbox, WorldState& state,
                    Outbox& out) = 0;
};

/// What one stationary agent detects from the ground truth between queries.
class SensorModel {
 public:
  virtual ~SensorModel() = default;
  /// Called with every WorldState; returns detection times to add to the log.
  virtual std::vector<double> Observe(const WorldState& truth) = 0;
};

class Mission {
 public:
  virtual ~Mission() = default;
  virtual std::string Name() const = 0;
  virtual std::unique_ptr<Coordinator> MakeCoordinator(const MissionSpec& spec) const = 0;
  /// Default: no ground truth besides the agents.
  virtual std::unique_ptr<GroundTruth> MakeGroundTruth(const MissionSpec& spec) const;
  /// Default: the sensor detects nothing (pure visitation).
  virtual std::unique_ptr<SensorModel> MakeSensorModel(const MissionSpec& spec,
                                                       std::uint32_t stationary) const;
  /// The component of mobile agent `id` when the mission flies its agents itself (the marsupial
  /// pair follows solved paths); nullptr (the default): the runtime's AgentComponent.
  virtual std::unique_ptr<Component> MakeAgent(const MissionSpec& spec, std::uint32_t id) const;
  /// Whether agents can decide for themselves (the decentralized variant, and the failover when
  /// the planner is lost). Default: yes.
  virtual bool SupportsDecentralized() const { return true; }
  /// Extra validation of the scenario for this mission.
  virtual Validation Validate(const MissionSpec& spec) const;
};

/// The mission named `name`, or nullptr. Known: "visitation-team", "pursuit", "tours",
/// "sensing", "marsupial", "mixed".
const Mission* FindMission(const std::string& name);
/// Names of the known missions, for error messages.
std::vector<std::string> MissionNames();

}  // namespace vigil::sim
