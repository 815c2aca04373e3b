#pragma once
/// \file
/// What a mission needs from the scenario beyond what every mission shares (MissionSpec): each
/// mission derives its own configuration struct from MissionConfig in its own folder (e.g.
/// sim/visitation/visitation_config.h, sim/pursuit/pursuit_setup.h), services/convert reads it
/// from the mission's part of the scenario schema (services/convert/mission_configs.cc, one line
/// per mission), and MissionSpec::config carries it to the mission's components. The runtime
/// itself never looks inside.

namespace vigil::sim {

/// Base of every mission's own configuration; polymorphic so MissionSpec::ConfigAs<T>() can tell
/// one mission's struct from another's. Derive from it virtually: a mission that composes others
/// (sim/mixed) derives from their configurations at once, and ConfigAs<T>() finds each.
class MissionConfig {
 public:
  virtual ~MissionConfig() = default;
};

}  // namespace vigil::sim
