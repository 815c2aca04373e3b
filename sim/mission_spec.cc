#include "sim/mission_spec.h"

#include <cmath>
#include <set>

#include "sim/lockstep.h"
#include "sim/msg/agent.h"

namespace vigil::sim {

const char* VariantName(Variant v) { return v == Variant::kCentral ? "central" : "decentralized"; }

bool ParseVariant(const std::string& text, Variant* out) {
  if (text == "central")
    *out = Variant::kCentral;
  else if (text == "decentralized")
    *out = Variant::kDecentralized;
  else
    return false;
  return true;
}

const char* FaultKindName(FaultKind k) {
  switch (k) {
    case FaultKind::kCrash:
      return "crash";
    case FaultKind::kRestart:
      return "restart";
    case FaultKind::kStart:
      return "start";
    case FaultKind::kPause:
      return "pause";
  }
  return "?";
}

bool ParseFaultKind(const std::string& text, FaultKind* out) {
  for (auto k : {FaultKind::kCrash, FaultKind::kRestart, FaultKind::kStart, FaultKind::kPause})
    if (text == FaultKindName(k)) {
      *out = k;
      return true;
    }
  return false;
}

std::uint64_t MissionSpec::Steps() const {
  return static_cast<std::uint64_t>(std::ceil(runtime.mission_time / runtime.step - 1e-9));
}

Point2 MissionSpec::NodePosition(std::int32_t node) const {
  if (const DepotSpec* d = DepotAt(node)) return d->position;
  if (node <= 0) return base;
  const int i = StationaryIndex(static_cast<std::uint32_t>(node));
  return i < 0 ? base : stationary[static_cast<std::size_t>(i)].position;
}

const DepotSpec* MissionSpec::DepotAt(std::int32_t node) const {
  if (!IsDepotNode(node)) return nullptr;
  for (const auto& d : depots)
    if (DepotNode(d.id) == node) return &d;
  return nullptr;
}

bool MissionSpec::IsNode(std::int32_t node) const {
  if (node == kBaseNode) return has_base;
  if (DepotAt(node) != nullptr) return true;
  return node > 0 && StationaryIndex(static_cast<std::uint32_t>(node)) >= 0;
}

int MissionSpec::StationaryIndex(std::uint32_t id) const {
  for (std::size_t i = 0; i < stationary.size(); ++i)
    if (stationary[i].id == id) return static_cast<int>(i);
  return -1;
}

const MobileSpec* MissionSpec::Mobile(std::uint32_t id) const {
  for (const auto& m : mobile)
    if (m.id == id) return &m;
  return nullptr;
}

Validation MissionSpec::Validate() const {
  auto finite_pos = [](double v) { return std::isfinite(v) && v > 0; };
  if (stationary.empty()) return FieldError{"stationary", "at least one stationary agent", "none"};
  if (mobile.empty()) return FieldError{"mobile", "at least one mobile agent", "none"};
  std::set<std::uint32_t> ids;
  for (std::size_t i = 0; i < stationary.size(); ++i) {
    const auto& s = stationary[i];
    if (s.id < 1 || !ids.insert(s.id).second)
      return FieldError{FieldPath("stationary", i, "id"), "a unique id >= 1", std::to_string(s.id)};
    if (s.id >= static_cast<std::uint32_t>(kDepotNodeBase))
      return FieldError{
          FieldPath("stationary", i, "id"),
          "an id below " + std::to_string(kDepotNodeBase) + " (depot nodes start there)",
          std::to_string(s.id)};
    if (!finite_pos(s.deadline))
      return FieldError{FieldPath("stationary", i, "deadline"), "a number > 0",
                        PrintNumber(s.deadline)};
    if (!std::isfinite(s.position.x()) || !std::isfinite(s.position.y()))
      return FieldError{FieldPath("stationary", i, "position"), "finite coordinates", ""};
    for (std::size_t k = 0; k < i; ++k)  // the rule of every command (core SamePlace)
      if (SamePlace(stationary[k].position, s.position))
        return FieldError{FieldPath("stationary", i, "position"),
                          "a position distinct from stationary[" + std::to_string(k) +
                              "]'s (closer than 1e-9 relative: one place)",
                          ""};
  }
  ids.clear();
  for (std::size_t i = 0; i < mobile.size(); ++i) {
    const auto& m = mobile[i];
    if (m.id < 1 || !ids.insert(m.id).second)
      return FieldError{FieldPath("mobile", i, "id"), "a unique id >= 1", std::to_string(m.id)};
    if (!finite_pos(m.speed))
      return FieldError{FieldPath("mobile", i, "speed"), "a number > 0", PrintNumber(m.speed)};
    if (!std::isfinite(m.fuel_capacity) || m.fuel_capacity < 0)
      return FieldError{FieldPath("mobile", i, "fuel_capacity"), "a number >= 0",
                        PrintNumber(m.fuel_capacity)};
    if (!std::isfinite(m.consumption_rate) || m.consumption_rate < 0)
      return FieldError{FieldPath("mobile", i, "consumption_rate"), "a number >= 0",
                        PrintNumber(m.consumption_rate)};
    if (m.fuel_capacity > 0 && (m.initial_fuel < 0 || m.initial_fuel > m.fuel_capacity))
      return FieldError{FieldPath("mobile", i, "initial_fuel"), "a number in [0, fuel_capacity]",
                        PrintNumber(m.initial_fuel)};
    if (m.fuel_capacity > 0 && !has_base && depots.empty())
      return FieldError{"depots",
                        "a base (is_base = true) or a priced depot (mobile agents have a fuel "
                        "capacity)",
                        "none"};
    if (m.start_node == 0 && !has_base)
      return FieldError{FieldPath("mobile", i, "start_stationary"),
                        "the id of a stationary agent (there is no base)", "0"};
    if (m.start_node > 0 && StationaryIndex(static_cast<std::uint32_t>(m.start_node)) < 0)
      return FieldError{FieldPath("mobile", i, "start_stationary"), "the id of a stationary agent",
                        std::to_string(m.start_node)};
  }
  if (!finite_pos(runtime.step))
    return FieldError{"runtime.step", "a number > 0", PrintNumber(runtime.step)};
  if (!finite_pos(runtime.mission_time) || runtime.mission_time / runtime.step > 1e7)
    return FieldError{"runtime.mission_time", "a number > 0 and at most 1e7 steps",
                      PrintNumber(runtime.mission_time)};
  if (!finite_pos(runtime.step_timeout))
    return FieldError{"runtime.step_timeout", "a number of seconds > 0",
                      PrintNumber(runtime.step_timeout)};
  if (!finite_pos(runtime.logger_grace))
    return FieldError{"runtime.logger_grace", "a number of seconds > 0",
                      PrintNumber(runtime.logger_grace)};
  return ValidateFaults(*this);
}

}  // namespace vigil::sim
