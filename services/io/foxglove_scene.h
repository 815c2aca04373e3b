#pragma once
/// \file
/// The map of a recorded mission as messages of Foxglove's well-known schemas, JSON-encoded, so
/// that Foxglove's 3D panel and Log panel show a `vigil record export --mcap` file without any
/// configuration: a `foxglove.SceneUpdate` per step (roads as lines, stationary agents as cubes
/// coloured by their slack against their deadline, depots and the base as cylinders, mobile
/// agents as spheres with a label) and a `foxglove.Log` per mission event. The JSON Schemas are
/// written here from Foxglove's schema reference (docs.foxglove.dev, "Message schemas").

#include <cstdint>
#include <map>
#include <string>

#include "recording.pb.h"
#include "scenario.pb.h"

namespace vigil::io {

class FoxgloveScene {
 public:
  /// The fixed part of the map comes from `scenario` (the recording's header.scenario_json).
  explicit FoxgloveScene(const pb::Scenario& scenario);

  /// JSON Schema (schema encoding "jsonschema") of foxglove.SceneUpdate.
  static const std::string& SceneUpdateSchema();
  /// JSON Schema of foxglove.Log.
  static const std::string& LogSchema();

  /// Keeps the latest state of the agent and slacks of the world.
  void Update(const pb::AgentStatePb& agent);
  void Update(const pb::WorldStatePb& world);
  /// True once an agent state was seen (before that a scene would show no agents).
  bool has_agents() const { return !agents_.empty(); }

  /// The whole scene as a foxglove.SceneUpdate JSON message stamped `time_ns`.
  std::string SceneUpdateJson(std::uint64_t time_ns) const;
  /// A mission event as a foxglove.Log JSON message (warning for a missed deadline, an agent
  /// out of fuel or a lost participant; info otherwise).
  std::string LogJson(const pb::MissionEventPb& event, const std::string& source,
                      std::uint64_t time_ns) const;

 private:
  pb::Scenario scenario_;
  double size_ = 1.0;  ///< size of a marker: 1/40 of the map's extent
  std::map<std::uint32_t, pb::AgentStatePb> agents_;
  pb::WorldStatePb world_;
};

}  // namespace vigil::io
