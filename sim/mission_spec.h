#pragma once
/// \file
/// What a runtime run flies, in plain C++ (built from the scenario by
/// services/convert/runtime_convert): the stationary agents, the mobile agents, the base, the
/// runtime options every mission shares, and the mission's own configuration (MissionConfig,
/// owned by the mission's folder). Field paths of Validate() use the scenario file's names.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/common/field_error.h"
#include "core/common/geometry.h"
#include "sim/mission_config.h"

namespace vigil::sim {

enum class Variant { kCentral, kDecentralized };
const char* VariantName(Variant v);
/// "central" | "decentralized"; false for anything else.
bool ParseVariant(const std::string& text, Variant* out);

struct StationarySpec {
  std::uint32_t id = 0;
  std::string name;
  Point2 position = Point2::Zero();
  double deadline = 0.0;  ///< r_i
};

/// A priced fuel depot of §3.2 (a scenario `depots[]` entry that is not the base): node
/// DepotNode(id). Refuelling takes no time; the agent buys what its command asks for.
struct DepotSpec {
  std::uint32_t id = 0;
  std::string name;
  Point2 position = Point2::Zero();
  double price = 0.0;  ///< c_k per unit of fuel (>= 0)
};

struct MobileSpec {
  std::uint32_t id = 0;
  std::string name;
  double speed = 0.0;
  double fuel_capacity = 0.0;     ///< 0 = fuel ignored
  double consumption_rate = 0.0;  ///< fuel per unit time in flight (f_c)
  double initial_fuel = 0.0;
  std::int32_t start_node = 0;  ///< stationary id, 0 = base
};

/// One injected fault (runtime.faults, `--fault`): at step `step` the participant named in the
/// plan ("agent/2", "sensor/3", "planner", "logger") crashes, restarts (a fresh process taking up
/// its old identity), starts (it was absent until then: a late joiner) or pauses for `seconds` of
/// wall clock (DDS only: SIGSTOP/SIGCONT; in one process a pause changes nothing).
enum class FaultKind { kCrash, kRestart, kStart, kPause };
const char* FaultKindName(FaultKind k);
/// "crash" | "restart" | "start" | "pause"; false for anything else.
bool ParseFaultKind(const std::string& text, FaultKind* out);

struct FaultSpec {
  std::uint64_t step = 0;
  std::string participant;
  FaultKind kind = FaultKind::kCrash;
  double seconds = 0.0;  ///< pause only

  bool operator==(const FaultSpec&) const = default;
};

struct RuntimeSpec {
  std::string mission = "visitation-team";
  Variant variant = Variant::kCentral;
  double step = 0.1;
  double mission_time = 100.0;
  /// Stationary agents per vigil-sensor process; 0 (the scenario leaves it out): chosen by
  /// SensorsPerProcess() from the set's size.
  std::uint32_t sensors_per_process = 0;
  double step_timeout = 10.0;
  /// Seconds the world holds the clock for a lost logger before it ends the run ("logger lost").
  double logger_grace = 30.0;
  /// Deterministic fault schedule, sorted by step (stable). Validate() checks it against the plan.
  std::vector<FaultSpec> faults;
};

struct MissionSpec {
  std::string name;
  std::uint64_t seed = 0;
  std::vector<StationarySpec> stationary;
  std::vector<MobileSpec> mobile;
  bool has_base = false;
  Point2 base = Point2::Zero();
  /// Priced depots (§3.2), scenario order; the base is not among them.
  std::vector<DepotSpec> depots;
  RuntimeSpec runtime;
  /// The configuration of the mission `runtime.mission` names (its own struct, e.g.
  /// sim::VisitationConfig); null when the scenario gives none (the mission's defaults apply).
  std::shared_ptr<const MissionConfig> config;

  /// `config` as the mission's own type, or nullptr when it is absent or of another mission.
  template <typename T>
  const T* ConfigAs() const {
    return dynamic_cast<const T*>(config.get());
  }

  /// Number of steps: ceil(mission_time / step).
  std::uint64_t Steps() const;
  /// Position of a node (stationary id, kBaseNode or a DepotNode()).
  Point2 NodePosition(std::int32_t node) const;
  /// The depot of node `node`, or nullptr (not a depot node, or no such depot).
  const DepotSpec* DepotAt(std::int32_t node) const;
  /// True for the base (when there is one), every stationary id and every depot node: what a
  /// command may name.
  bool IsNode(std::int32_t node) const;
  /// Index of stationary `id` in `stationary`, or -1.
  int StationaryIndex(std::uint32_t id) const;
  const MobileSpec* Mobile(std::uint32_t id) const;
  Validation Validate() const;
};

}  // namespace vigil::sim
