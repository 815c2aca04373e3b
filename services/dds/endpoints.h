#pragma once
/// \file
/// What each participant of a plan writes and reads over DDS: the lock-step topics of its
/// components plus the run's side topics (vigil/MissionConfig, vigil/Control). One source for the
/// start-up matching check (dds_process.cc) and for the access grants of a secure set.

#include <map>
#include <string>
#include <vector>

#include "services/security/access_grant.h"
#include "sim/envelope.h"
#include "sim/mission_spec.h"
#include "sim/process_plan.h"

namespace vigil::ddsbus {

/// DDS topic name of a lock-step topic ("vigil/AgentState").
std::string TopicPath(sim::Topic t);
inline constexpr const char* kConfigTopic = "vigil/MissionConfig";
inline constexpr const char* kControlTopic = "vigil/Control";
/// The members' answers to vigil/Control notes (the join handshake's "matched"): a topic of its
/// own so that each member's writer matches the world's reader only, not every member's.
inline constexpr const char* kControlReplyTopic = "vigil/ControlReply";

/// The lock-step topics a plan entry writes and reads (its components' topics plus Clock for a
/// member, StepDone for the world).
struct Endpoints {
  std::vector<sim::Topic> pubs, subs;
};
Endpoints EndpointsOf(const sim::ProcessSpec& p, const sim::MissionSpec& spec);
/// EndpointsOf, but for a participant the user runs (`external` names, vigil launch --external)
/// only the readers the protocol requires of it: Clock, and AgentCommand for a central agent.
/// What other participants may count on matching (start-up and the join handshake).
Endpoints ExpectedOf(const sim::ProcessSpec& p, const sim::MissionSpec& spec,
                     const std::vector<std::string>& external);
/// ExpectedOf of every entry of `plan`, by name. Computed once per process: building an entry's
/// components is not cheap, and the start-up checks run on every discovery event (at 101
/// processes, computing them inside the check kept both cores busy for minutes).
std::map<std::string, Endpoints> ExpectedEndpoints(const std::vector<sim::ProcessSpec>& plan,
                                                   const sim::MissionSpec& spec,
                                                   const std::vector<std::string>& external);

/// Why a sample's payload disagrees with its source stamp ("" when it agrees): a StepDone of
/// another participant, an AgentState or SensorQuery of another agent. Readers drop such samples
/// (with the partition check in DdsTransport, a participant can speak only as itself).
std::string SourceDisagreement(const sim::Envelope& e);

/// Names of the participants that are not in the plan but take part in a set.
inline constexpr const char* kLauncher = "launcher";  ///< vigil launch: reads Clock, writes Control
inline constexpr const char* kObserver = "observer";  ///< reads every topic, writes nothing

/// Access grants of every participant of `spec`'s plan, plus the launcher and one observer: the
/// world alone writes Clock, WorldState, MissionEvent and MissionConfig; the planner alone writes
/// AgentCommand; agents write AgentState and SensorQuery; sensors write SensorReport; the logger
/// and the observer only read; every member writes StepDone and reads Clock and MissionConfig;
/// the world and the launcher write Control, the plan and the launcher read it; the members write
/// ControlReply (their join answers) and the world reads it.
std::vector<security::AccessGrant> AccessGrants(const sim::MissionSpec& spec);

}  // namespace vigil::ddsbus
