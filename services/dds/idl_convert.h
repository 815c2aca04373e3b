#pragma once
/// \file
/// IDL-generated DDS types (vigil_idl) <-> the runtime's plain message structs, one .cc per message
/// family (idl_convert_{clock,agent,sensor,mission,belief}.cc). Lossless both ways: a sample read
/// from DDS equals the one published, which the DDS/in-process determinism test relies on.

#include <cstdint>
#include <string>
#include <vector>

#include "sim/envelope.h"
#include "sim/mission_spec.h"
#include "vigil.h"

namespace vigil::ddsbus {

void StampToIdl(const sim::Envelope& e, vigil_idl::Stamp* s);
void StampFromIdl(const vigil_idl::Stamp& s, sim::Envelope* e);

// clock family
vigil_idl::Clock ToIdl(const sim::Envelope& e, const sim::Clock& m);
vigil_idl::StepDone ToIdl(const sim::Envelope& e, const sim::StepDone& m);
sim::Envelope FromIdl(const vigil_idl::Clock& m);
sim::Envelope FromIdl(const vigil_idl::StepDone& m);
// agent family
vigil_idl::AgentState ToIdl(const sim::Envelope& e, const sim::AgentState& m);
/// The state's fields alone (the stamp left empty), also carried by Clock.resume.
vigil_idl::AgentState AgentToIdl(const sim::AgentState& m);
sim::AgentState AgentFromIdl(const vigil_idl::AgentState& d);
vigil_idl::AgentCommand ToIdl(const sim::Envelope& e, const sim::AgentCommand& m);
sim::Envelope FromIdl(const vigil_idl::AgentState& m);
sim::Envelope FromIdl(const vigil_idl::AgentCommand& m);
// sensor family
vigil_idl::SensorQuery ToIdl(const sim::Envelope& e, const sim::SensorQuery& m);
vigil_idl::SensorReport ToIdl(const sim::Envelope& e, const sim::SensorReport& m);
sim::Envelope FromIdl(const vigil_idl::SensorQuery& m);
sim::Envelope FromIdl(const vigil_idl::SensorReport& m);
// mission family
vigil_idl::WorldState ToIdl(const sim::Envelope& e, const sim::WorldState& m);
vigil_idl::MissionEvent ToIdl(const sim::Envelope& e, const sim::MissionEvent& m);
sim::Envelope FromIdl(const vigil_idl::WorldState& m);
sim::Envelope FromIdl(const vigil_idl::MissionEvent& m);
// belief family (the pursuit authority's path belief)
vigil_idl::PursuitBelief ToIdl(const sim::Envelope& e, const sim::PursuitBelief& m);
sim::Envelope FromIdl(const vigil_idl::PursuitBelief& m);

/// MissionConfig.protocol_version of this build (2: Clock.dropped/joined/resume, vigil/Control;
/// 3: every writer publishes in the partition named like its participant, readers check it;
/// 4: topic 8, vigil/PursuitBelief, so Clock.expected and StepDone.published have 9 counts;
/// 5: the join handshake, Control events "joining", "matched" and "awaited", and the members'
/// topic vigil/ControlReply; 6: priced depots: AgentState.fuel_bought, AgentCommand.fuel_target,
/// MissionConfig.depots, depot nodes 1000000 + id and MissionEvent kind 8, "purchase"); 7: the
/// logger no longer reads vigil/StepDone (the world is its only reader, so a member's StepDone
/// writer matches one reader).
inline constexpr std::uint32_t kProtocolVersion = 7;

/// The run's configuration as the world announces it (MissionConfig topic).
struct RunConfig {
  std::uint32_t protocol_version = kProtocolVersion;
  /// "<wall ns, 19 digits>-<host>-<pid>": run ids of two worlds compare as their start times.
  std::string run_id;
  std::string scenario_json;
  std::string variant;
  std::string mission;
  double mission_time = 0.0;  ///< steps * step, as the world runs it
  std::vector<std::string> participants;
  std::string origin;  ///< GUID prefix of the world that announced it (set on receipt)
};
vigil_idl::MissionConfig ConfigToIdl(const RunConfig& c, const sim::MissionSpec& spec);
RunConfig ConfigFromIdl(const vigil_idl::MissionConfig& m);

/// What `vigil launch` tells the world about a process (vigil/Control).
struct ControlNote {
  std::string run_id;
  std::string participant;
  std::string event;  ///< one of the k...Event names below
  std::string detail;
  std::string origin;        ///< GUID prefix of the writer (set on receipt)
  std::int64_t wall_ns = 0;  ///< when it happened (a kill: when it was sent); 0 = at publication
};
/// Which topic a Control sample travels on: vigil/Control (the world's and the launcher's notes)
/// or vigil/ControlReply (the members' answers, read by the world alone).
enum class ControlChannel { kNotes = 0, kReplies = 1 };
/// vigil/Control events (docs/protocol.md): who sends them, to whom.
inline constexpr const char* kDiedEvent = "died";        ///< launcher -> world: a process died
inline constexpr const char* kLostEvent = "lost";        ///< world -> members: a member was lost
inline constexpr const char* kJoiningEvent = "joining";  ///< world -> members: match joiner X
inline constexpr const char* kMatchedEvent = "matched";  ///< member -> world (reply): matched X
inline constexpr const char* kAwaitedEvent = "awaited";  ///< world -> launcher: X is due now
vigil_idl::Control ControlToIdl(const ControlNote& c);
ControlNote ControlFromIdl(const vigil_idl::Control& d);

}  // namespace vigil::ddsbus
