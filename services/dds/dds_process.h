#pragma once
/// \file
/// The lock-step loops of the DDS processes (services/bin mains are thin wrappers around these).
///
/// World: reads the scenario, announces the MissionConfig (transient-local), waits until every
/// participant of the plan announced ready (after its own endpoints matched), then publishes
/// Clock{k}, runs its components on the samples of k-1 and waits for every StepDone{k}. A
/// participant that stops answering (liveliness lost, or no StepDone within runtime.step_timeout)
/// ends the run: the world publishes a final Clock naming it, so the logger closes the recording.
/// Member (sensor, agent, planner, logger): learns the run from the MissionConfig, waits for its
/// endpoints to match, announces ready, then for each Clock{k} waits until it holds the number of
/// samples of step k-1 the clock announces, runs its components and publishes StepDone{k}.
///
/// Membership, loss and faults follow sim/lockstep.h (docs/runtime.md): the world admits each
/// member by its DDS identity at start-up and ignores any other writer of that name; a member is
/// lost when vigil launch reports its death (vigil/Control), when it leaves, or when it misses
/// StepDone for runtime.step_timeout; the run goes on without it.
///
/// Exit codes: 0 done, 1 runtime failure (message on stderr says what), 2 bad input or profile,
/// 3 (members) dropped from the run by the world, 130 stopped by SIGINT/SIGTERM (the loops poll
/// ScopedInterrupt's flag, which the caller keeps alive: ProcessMain does).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "services/dds/dds_transport.h"
#include "sim/process_plan.h"

namespace vigil::ddsbus {

struct ProcessOptions {
  int domain = 0;
  std::string profile = "deploy/profiles/vigil.xml";
  double discovery_timeout = 30.0;  ///< seconds to wait for the configuration and for matching
  std::string run_id;  ///< the run to take part in (vigil launch passes it); empty: the first seen
  double lease = 0.0;  ///< participant lease in seconds (0: the profile's)
  int participant_id = -1;  ///< DDS participant id (its ports); -1: the first free one
  /// After a run that ended well, exit without deleting the participant (so without telling
  /// the others it left); vigil launch asks for it in big sets of simple discovery, where Fast
  /// DDS 2.9.1 aborts a process on PDP.cpp:1140 when many participants leave at once
  /// (docs/runtime.md, "Teardown").
  bool leave_silently = false;
  /// A secure set's security directory (vigil security init); empty: plain DDS. The process
  /// checks its files (exit 2 naming the file and the reason) and joins with DDS Security.
  std::string security_dir;
  /// IPv4 addresses of the set's hosts (unicast discovery across hosts, docs/hosts.md).
  std::vector<std::string> peers;
  /// Participants of the plan that the user runs (vigil launch --external): their endpoints are
  /// their own, so only the ones the protocol obliges them to have are waited for (Clock, and
  /// AgentCommand for an agent of a central run: docs/protocol.md).
  std::vector<std::string> external;
  // world only
  std::string scenario;
  std::string variant;              ///< overrides the scenario's runtime.variant when set
  double mission_time = 0.0;        ///< overrides runtime.mission_time when > 0
  double rate_hz = 0.0;             ///< > 0: free-running, one step every 1/rate s of wall clock
  std::vector<std::string> faults;  ///< --fault texts, added to runtime.faults
  // sensor, agent only
  bool join = false;  ///< a restarted or late process: wait for the Clock that admits it
  // logger only
  std::string out;      ///< recording path
  bool resume = false;  ///< append to `out` (a respawned logger) instead of creating it
};

/// What a member logs at the final Clock, followed by the step and the end reason.
inline constexpr const char* kRunEndedNote = "the run ended at step ";

/// The run a world announced (its MissionConfig), as members and observers plan it: the
/// scenario with the world's variant and mission time, without the fault schedule (the world
/// applies it). Throws io::InputError naming the field of a bad scenario.
sim::MissionSpec SpecOfConfig(const RunConfig& config);

/// `transport` receives the process's participant, which the caller deletes once the run is over
/// (with DdsTransport::Leave: leaving can hang in a secure set).
int RunWorld(const ProcessOptions& opts, std::unique_ptr<DdsTransport>* transport);
/// `ids`: stationary ids (sensor) or the mobile id (agent); empty for planner and logger.
int RunMember(sim::Role role, const std::vector<std::uint32_t>& ids, const ProcessOptions& opts,
              std::unique_ptr<DdsTransport>* transport);

}  // namespace vigil::ddsbus
