#pragma once
/// \file
/// The DDS bus: one Fast DDS DomainParticipant per process, one topic per runtime Topic, QoS from
/// the XML profile (deploy/profiles/vigil.xml). Received samples are kept by step until the
/// process's lock-step loop takes them. Fast DDS headers are included by dds_transport.cc only.

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "services/dds/idl_convert.h"
#include "services/dds/listener_steps.h"
#include "sim/envelope.h"
#include "sim/mission_spec.h"

namespace vigil::ddsbus {

/// StepDone.step of the "ready" announcement a participant sends before step 0.
inline constexpr std::uint64_t kReadyStep = ~std::uint64_t{0};
/// Seconds between repeats of the ready announcement while a member waits for Clock{0}.
inline constexpr double kReadyRepeat = 0.25;

/// A "ready" announcement: which participant (its DDS identity) and when it came.
struct ReadyNote {
  std::string origin;  ///< GUID prefix of the announcing participant
  std::uint64_t order =
      0;  ///< arrival order over all announcements (a later one is a newer process)
};

/// What the transport received, by step. Accessed under the transport's lock (see Wait).
struct Received {
  std::map<std::uint64_t, std::vector<sim::Envelope>> by_step;
  std::map<std::string, ReadyNote> ready;  ///< latest ready announcement per participant name
  std::uint64_t ready_count = 0;
  std::map<std::string, std::string> gone;   ///< participants (by origin) that left: why
  std::vector<ControlNote> notes;            ///< vigil/Control samples, in arrival order
  std::map<std::string, RunConfig> configs;  ///< every MissionConfig seen, by run id
  /// Remote participants named "world" (by origin), from participant discovery: a world waits
  /// for each one's MissionConfig before it starts, so that the older run on a domain always wins.
  std::set<std::string> worlds;
  std::uint64_t floor = 0;  ///< samples stamped below this step are stale and not kept
  /// Samples dropped by the source check, by reason (a forged stamp, a payload naming another
  /// participant): counted, never kept.
  std::map<std::string, std::uint64_t> refused;
  /// Remote endpoints matched with our writer (`matched_readers`) and our reader
  /// (`matched_writers`) of each topic, by the GUID prefix of their participant: how many.
  std::array<std::map<std::string, int>, sim::kTopicCount> matched_readers, matched_writers;
  /// Participant names by GUID prefix, from discovery: the partition its writers publish in,
  /// else (no writer of it heard of yet) the participant name it announced.
  std::map<std::string, std::string> name_of;
  /// Names of the remote participants whose endpoints matched ours on `t` (readers of our writer
  /// when `readers`, else writers to our reader). Counting names, not endpoints, keeps a launcher's
  /// or a viewer's reader from standing in for a member's (one Clock reader per host's launcher
  /// once let a world start before a sensor's reader matched, over a Discovery Server).
  std::set<std::string> MatchedNames(sim::Topic t, bool readers) const;
  /// A remote endpoint on a lock-step topic as discovery described it (the type name, QoS, data
  /// representation and partitions a foreign participant can get wrong).
  struct RemoteEndpoint {
    std::string origin;  ///< GUID prefix of its participant
    int topic = 0;
    bool writer = false;
    std::string type;
    int reliability = 0, durability = 0;  ///< Fast DDS policy kinds
    std::vector<std::int16_t> representation;
    std::size_t partitions = 0;
  };
  /// Every remote endpoint on a lock-step topic, by endpoint GUID (kept for the whole run: it is
  /// judged when a start-up fails, against the endpoints this participant has by then).
  std::map<std::string, RemoteEndpoint> remote_endpoints;
};

class DdsTransport {
 public:
  /// Loads `profile_file` and joins `domain` as `name`. Throws std::runtime_error saying what to
  /// do.
  /// `lease_seconds` > 0 overrides the profile's participant lease (how long others keep this
  /// participant when it is silent, e.g. paused).
  /// `participant_id` >= 0 fixes the participant id (its ports) instead of the first free one: a
  /// respawned process must not take the ports of the one that died while the others still keep
  /// the dead one (until its lease expires, a newcomer on those ports is never discovered).
  /// `security`: the DDS Security participant properties (dds.sec.*) of a secure set, empty for
  /// a plain one. Every writer publishes in the partition `name`; readers take every partition
  /// and drop a sample whose source stamp is not its writer's partition (Received::refused).
  /// `initial_peers`: IPv4 addresses of the hosts of a set spread over several hosts (unicast
  /// discovery, docs/hosts.md), added to the profile's initial peers; every participant id of
  /// each address up to the profile's maxInitialPeersRange is tried.
  using Properties = std::vector<std::pair<std::string, std::string>>;
  DdsTransport(int domain, const std::string& name, const std::string& profile_file,
               double lease_seconds = 0.0, int participant_id = -1, const Properties& security = {},
               const std::vector<std::string>& initial_peers = {});
  ~DdsTransport();
  DdsTransport(const DdsTransport&) = delete;
  DdsTransport& operator=(const DdsTransport&) = delete;

  const std::string& name() const { return name_; }

  /// Reader of the transient-local MissionConfig (members) or its writer (the world).
  void SubscribeConfig();
  void PublishConfig(const RunConfig& config, const sim::MissionSpec& spec);
  /// vigil/Control: a writer (launcher, world) and/or a reader (world, members, launcher);
  /// vigil/ControlReply (`channel` kReplies): the members' answers, read by the world alone.
  void CreateControl(bool write, bool read, ControlChannel channel = ControlChannel::kNotes);
  void PublishControl(const ControlNote& note, ControlChannel channel = ControlChannel::kNotes);
  /// This participant's own identity (GUID prefix), as others see it in Envelope::origin.
  std::string Origin() const;

  /// Profile of the lock-step readers created next ("vigil_reader"; the logger's is
  /// "vigil_logger_reader": transient-local, so a respawned logger gets what it missed).
  void SetReaderProfile(const std::string& profile);
  /// The reader of `t` created next takes only the partitions `names` (the other writers of a
  /// topic this participant also writes), instead of every partition: Fast DDS 2.9 delivers a
  /// participant's own samples back to its matching reader, which vigil drops (an agent's own
  /// AgentState was ~10 % of its CPU, docs/runtime.md).
  void ReadOnlyFrom(sim::Topic t, const std::vector<std::string>& names);
  /// Writers for `pubs`, readers for `subs` (Clock and StepDone included as the role needs).
  void CreateEndpoints(const std::vector<sim::Topic>& pubs, const std::vector<sim::Topic>& subs);
  void Publish(const sim::Envelope& e);
  /// Stores an own sample as if received (own samples are not delivered back by DDS).
  void Loopback(const sim::Envelope& e);
  /// Matched remote endpoints of our writer / reader of `t` (-1 when we have none).
  /// The remote endpoints of `rx` on topics this participant reads (writers) or writes (readers)
  /// whose type name, QoS, data representation or partition differ from the protocol's, as text:
  /// "NAME's writer of vigil/T: what differs", "; "-separated, "" when none. A start-up failure
  /// says this (docs/protocol.md, "Other DDS implementations") instead of only who is missing.
  std::string Incompatible(const Received& rx) const;
  int MatchedReaders(sim::Topic t) const;
  int MatchedWriters(sim::Topic t) const;
  /// Waits for every writer's samples to be acknowledged (before leaving), at most `seconds`.
  void Flush(double seconds);

  /// Blocks until `ready(received)` is true (returns true), `seconds` pass or `*stop` is set
  /// (returns false). `ready` runs under the lock and may modify the store (take samples).
  /// While the caller waits, `ready` is also evaluated by the transport thread that stores each
  /// sample, and the caller is woken only once it holds: a sample that completes nothing costs
  /// no wake-up of the waiting thread (docs/runtime.md, "Cost and scale"). So `ready` must not
  /// call into Fast DDS (the transport thread holds Fast DDS's reader lock), only read the store,
  /// the matched counts and its own captures.
  ///
  /// `offer`: steps the listener threads may take themselves while the caller waits
  /// (listener_steps.h): after storing a sample, a listener asks the offer first and runs the
  /// step it grants, and only then evaluates `ready`; the caller's thread asks it too before it
  /// sleeps. With an offer, `seconds` counts from the last step taken. A step that throws ends
  /// the wait: the exception is rethrown here.
  bool Wait(const std::function<bool(Received&)>& ready, double seconds,
            const std::atomic<bool>* stop = nullptr, const StepOffer<Received>* offer = nullptr);
  /// Leaves the domain: deletes the participant in a thread of its own and waits at most
  /// `seconds`. False when that did not finish: Fast DDS 2.9.1 can deadlock there in a secure set
  /// (SecurityManager::remove_participant against remove_writer; seen as a world that never exited
  /// after a completed run). The deletion then goes on (or hangs) in the background, and the caller
  /// must end the process with std::_Exit once its work is written (a normal exit would wait).
  static bool Leave(std::unique_ptr<DdsTransport> transport, double seconds);
  /// Runs `f` under the lock.
  void With(const std::function<void(Received&)>& f);

  struct Impl;  ///< Fast DDS side (dds_transport.cc)

 private:
  std::unique_ptr<Impl> impl_;
  std::string name_;
};

}  // namespace vigil::ddsbus
