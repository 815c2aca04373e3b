#pragma once
/// \file
/// Which processes make up a run, and which components each one hosts. The same plan drives the
/// DDS process set (`vigil launch`: one process per entry) and the in-process run (one ProcessHost
/// per entry), which is why both produce the same samples with the same sources and sequences.
///
/// Central: world, sensor x ceil(n / SensorsPerProcess()), agent x m, planner, logger.
/// Decentralized: the same without the planner.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sim/component.h"
#include "sim/components/logger.h"
#include "sim/mission_spec.h"

namespace vigil::sim {

enum class Role { kWorld, kSensor, kAgent, kPlanner, kLogger };
const char* RoleName(Role r);

/// The one place a participant's name is made: "world", "planner", "logger", "agent/2",
/// "sensor/3" or "sensor/1-3" (a process holding several stationary agents, first-last id).
/// The plan, the DDS processes and the launcher all name participants through it.
std::string ParticipantName(Role role, const std::vector<std::uint32_t>& ids);

struct ProcessSpec {
  std::string name;  ///< participant name: "world", "sensor/3", "sensor/1-3", "agent/2", ...
  Role role = Role::kWorld;
  std::vector<std::uint32_t> ids;  ///< stationary ids (sensor) or the mobile id (agent)
};

/// Most vigil-sensor processes a plan makes when the scenario leaves runtime.sensors_per_process
/// out. Each participant costs every other one discovery traffic and a wake-up per sample it
/// reads, so a set's cost grows faster than its size (docs/runtime.md has the measurements).
inline constexpr std::uint32_t kAutoSensorProcesses = 8;

/// runtime.sensors_per_process when the scenario gives it, else ceil(n / kAutoSensorProcesses)
/// for n stationary agents (1 up to 8 of them: small sets keep one process per sensor).
std::uint32_t SensorsPerProcess(const MissionSpec& spec);

std::vector<ProcessSpec> PlanProcesses(const MissionSpec& spec);

/// The components of one process. `sink` is used by the logger only (may be null elsewhere).
/// Throws std::invalid_argument when the mission is unknown.
std::vector<std::unique_ptr<Component>> MakeComponents(const ProcessSpec& p,
                                                       const MissionSpec& spec, RecordSink* sink);

/// Runs a process's components for one step and stamps what they publish: step, time, source,
/// per-source sequence, wall clock. Non-world processes end every step with their StepDone.
class ProcessHost {
 public:
  ProcessHost(std::string name, bool is_world, std::vector<std::unique_ptr<Component>> components);
  const std::string& name() const { return name_; }
  bool is_world() const { return is_world_; }
  /// Union of the components' subscriptions / publications (+ Clock, StepDone as the role needs).
  std::vector<Topic> Subscriptions() const;
  std::vector<Topic> Publications() const;
  bool Subscribes(Topic t) const { return sub_[static_cast<int>(t)]; }

  /// The world's Clock of a step, stamped (the world publishes it before its components run).
  Envelope StampClock(const Clock& clock);
  /// A respawned process takes up its predecessor's sequence (a resumed logger: docs/runtime.md).
  void SetSequence(std::uint64_t next) { seq_ = next; }
  /// One step: `inbox` = samples stamped ctx.step - 1 on Subscriptions(), in consumption order.
  std::vector<Envelope> Step(const StepContext& ctx, std::span<const Envelope> inbox);

 private:
  Envelope Stamp(const StepContext& ctx, Payload p);
  std::string name_;
  bool is_world_;
  std::vector<std::unique_ptr<Component>> components_;
  std::vector<std::vector<bool>> component_sub_;
  std::vector<bool> sub_ = std::vector<bool>(kTopicCount, false);
  std::uint64_t seq_ = 0;
  TopicCounts counts_{};
};

}  // namespace vigil::sim
