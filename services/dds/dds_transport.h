#pragma once
/// \file
/// The DDS bus: one Fast DDS DomainParticipant per process, one topic per runtime Topic, QoS from
/// the XML profile (deploy/profiles/vigil.xml). Received samples are kept by step until the
/// process's lock-step loop takes them. Fast DDS headers are included by dds_transport.cc only.

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "services/dds/idl_convert.h"
#include "sim/envelope.h"
#include "sim/mission_spec.h"

namespace vigil::ddsbus {

/// StepDone.step of the "ready" announcement a participant sends before step 0.
inline constexpr std::uint64_t kReadyStep = ~std::uint64_t{0};
/// Seconds between repeats of the ready announcement while a member waits for Clock{0}.
inline constexpr double kReadyRepeat = 0.25;

/// What the transport received, by step. Accessed under the transport's lock (see Wait).
struct Received {
  std::map<std::uint64_t, std::vector<sim::Envelope>> by_step;
  std::map<std::uint64_t, sim::TopicCounts> counts;
  std::set<std::string> ready;        ///< participants that announced ready
  std::vector<std::string> problems;  ///< liveliness lost / writer unmatched, as text
  bool has_config = false;
  RunConfig config;
  std::string foreign_config;  ///< a second, different run on the domain (its run id)
};

class DdsTransport {
 public:
  /// Loads `profile_file` and joins `domain` as `name`. Throws std::runtime_error saying what to
  /// do.
  DdsTransport(int domain, const std::string& name, const std::string& profile_file);
  ~DdsTransport();
  DdsTransport(const DdsTransport&) = delete;
  DdsTransport& operator=(const DdsTransport&) = delete;

  const std::string& name() const { return name_; }
  /// The process's name once known (members learn theirs from the plan); own samples are ignored.
  void SetName(const std::string& name);

  /// Reader of the transient-local MissionConfig (members) or its writer (the world).
  void SubscribeConfig();
  void PublishConfig(const RunConfig& config, const sim::MissionSpec& spec);

  /// Writers for `pubs`, readers for `subs` (Clock and StepDone included as the role needs).
  void CreateEndpoints(const std::vector<sim::Topic>& pubs, const std::vector<sim::Topic>& subs);
  void Publish(const sim::Envelope& e);
  /// Stores an own sample as if received (own samples are not delivered back by DDS).
  void Loopback(const sim::Envelope& e);
  /// Matched remote endpoints of our writer / reader of `t` (-1 when we have none).
  int MatchedReaders(sim::Topic t) const;
  int MatchedWriters(sim::Topic t) const;
  /// Waits for every writer's samples to be acknowledged (before leaving), at most `seconds`.
  void Flush(double seconds);

  /// Blocks until `ready(received)` is true (returns true), `seconds` pass or `*stop` is set
  /// (returns false). `ready` runs under the lock and may modify the store (take samples).
  bool Wait(const std::function<bool(Received&)>& ready, double seconds,
            const std::atomic<bool>* stop = nullptr);
  /// Runs `f` under the lock.
  void With(const std::function<void(Received&)>& f);

  struct Impl;  ///< Fast DDS side (dds_transport.cc)

 private:
  std::unique_ptr<Impl> impl_;
  std::string name_;
};

}  // namespace vigil::ddsbus
