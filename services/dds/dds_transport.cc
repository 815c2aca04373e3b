// Every Fast DDS include of vigil lives in this file (each such translation unit costs ~6 s to
// compile).
#include "services/dds/dds_transport.h"
#include "services/dds/endpoints.h"
#include "services/dds/protocol_check.h"
#include "services/dds/sample_store.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <sstream>

#include <spdlog/spdlog.h>

#include "services/dds/guid_text.h"
#include "vigilPubSubTypes.h"

namespace vigil::ddsbus {

namespace fdds = eprosima::fastdds::dds;
using RC = eprosima::fastrtps::types::ReturnCode_t;

// The store, its lock and the Wait in progress are SampleStore's (sample_store.h). Lock order:
// Fast DDS calls listeners with its reader/writer mutex held, and the listeners take `mu`. So
// nothing may call into Fast DDS while holding `mu` (a status getter under `mu` once deadlocked a
// logger at start-up): matched counts are kept here, written by the listeners.
struct DdsTransport::Impl : SampleStore {
  std::array<std::atomic<int>, sim::kTopicCount> matched_readers{};  ///< per topic, of our writer
  std::array<std::atomic<int>, sim::kTopicCount> matched_writers{};  ///< per topic, of our reader
  std::string self;

  fdds::DomainParticipant* participant = nullptr;
  fdds::Publisher* publisher = nullptr;
  fdds::Subscriber* subscriber = nullptr;
  std::map<int, fdds::Topic*> topics;
  std::map<int, fdds::DataWriter*> writers;
  std::map<int, fdds::DataReader*> readers;
  std::vector<std::unique_ptr<fdds::DataReaderListener>> listeners;
  std::vector<std::unique_ptr<fdds::DataWriterListener>> writer_listeners;
  fdds::Topic* config_topic = nullptr;
  fdds::DataWriter* config_writer = nullptr;
  fdds::DataReader* config_reader = nullptr;

  std::string own_origin;
  /// vigil/Control and vigil/ControlReply (ControlChannel), their writer and reader.
  std::array<fdds::Topic*, 2> control_topic{};
  std::array<fdds::DataWriter*, 2> control_writer{};
  std::array<fdds::DataReader*, 2> control_reader{};
  std::unique_ptr<fdds::DomainParticipantListener> participant_listener;
  std::string reader_profile = "vigil_reader";
  /// Readers that take only some partitions (ReadOnlyFrom), each with a subscriber of its own.
  std::map<int, std::vector<std::string>> reader_partitions;
  /// The partition each remote writer publishes in, by writer GUID, from discovery (which runs
  /// before the writer is matched, so before its first sample). Under DDS Security a
  /// participant's permissions allow one partition, its own name: so a sample's source stamp is
  /// checked against the certificate behind it (docs/security.md).
  std::map<std::string, std::string> writer_partition;
  /// Which lock-step topics we read and write, and the durability our reader asks for: read by
  /// the discovery listener (which must not call into Fast DDS) to check remote endpoints.
  std::array<std::atomic<bool>, sim::kTopicCount> reads{}, writes{};
  std::array<std::atomic<int>, sim::kTopicCount> reader_durability{};
  bool secure = false;                           ///< joined with DDS Security
  std::set<std::string> unauthenticated_worlds;  ///< discovered "world"s not yet authenticated

  /// The source check: the partition of the writer of a sample must be the sample's source
  /// stamp (and the payload must agree with it). A sample that fails is counted and dropped.
  bool Admit(const std::string& writer, const std::string& source, const std::string& why_not) {
    const auto it = writer_partition.find(writer);
    const std::string partition = it == writer_partition.end() ? "(unknown)" : it->second;
    std::string reason;
    if (partition != source)
      reason = "stamped '" + source + "' by a writer in partition '" + partition + "'";
    else if (!why_not.empty())
      reason = why_not;
    if (reason.empty()) return true;
    if (rx.refused[reason]++ == 0)
      spdlog::warn("refused a sample {} (the first of its kind)", reason);
    return false;
  }

  void Push(sim::Envelope e, std::string origin, const std::string& writer) {
    bool wake = true;
    {
      std::unique_lock<std::mutex> lock(mu);
      if (origin == own_origin) return;
      if (!Admit(writer, e.source, SourceDisagreement(e))) return;
      e.rx_wall_ns = sim::WallNanos();
      e.origin = std::move(origin);
      if (const auto* d = std::get_if<sim::StepDone>(&e.payload); d && d->step == kReadyStep) {
        rx.ready[d->participant] = ReadyNote{e.origin, ++rx.ready_count};
      } else if (e.step >= rx.floor) {
        rx.by_step[e.step].push_back(std::move(e));
      }
      wake = AfterStore(lock);
    }
    if (wake) cv.notify_all();
  }
  /// A remote endpoint of participant `origin` matched (`change` > 0) or unmatched ours on `t`.
  void CountMatch(std::array<std::map<std::string, int>, sim::kTopicCount> Received::*which,
                  sim::Topic t, const std::string& origin, int change) {
    {
      std::lock_guard<std::mutex> lock(mu);
      auto& per = (rx.*which)[static_cast<int>(t)];
      if ((per[origin] += change) <= 0) per.erase(origin);
    }
    cv.notify_all();
  }
  /// Liveliness, matching and authentication changes: logged (spdlog is thread-safe and calls
  /// nothing of Fast DDS, so listeners may log).
  static void Problem(const std::string& text) { spdlog::debug("{}", text); }
};

namespace {

std::string OriginOf(const eprosima::fastrtps::rtps::InstanceHandle_t& handle);

// The writer's participant (the publication handle is the writer's GUID).
std::string OriginOf(const fdds::SampleInfo& info) { return OriginOf(info.publication_handle); }

// The writer itself (its whole GUID), the key of DdsTransport::Impl::writer_partition.
std::string WriterOf(const fdds::SampleInfo& info) {
  eprosima::fastrtps::rtps::GUID_t guid;
  eprosima::fastrtps::rtps::iHandle2GUID(guid, info.publication_handle);
  return GuidText(guid);
}

std::string OriginOf(const eprosima::fastrtps::rtps::InstanceHandle_t& handle) {
  eprosima::fastrtps::rtps::GUID_t guid;
  eprosima::fastrtps::rtps::iHandle2GUID(guid, handle);
  return PrefixText(guid.guidPrefix);
}

template <typename T>
class SampleListener : public fdds::DataReaderListener {
 public:
  SampleListener(DdsTransport::Impl* impl, sim::Topic topic) : impl_(impl), topic_(topic) {}
  void on_data_available(fdds::DataReader* reader) override {
    T sample;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == RC::RETCODE_OK)
      if (info.valid_data) impl_->Push(FromIdl(sample), OriginOf(info), WriterOf(info));
  }
  void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& s) override {
    // Informational only: a paused process loses liveliness and regains it (not a loss).
    if (s.not_alive_count_change > 0)
      impl_->Problem(std::string("liveliness lost on a ") + sim::TopicName(topic_) + " writer of " +
                     OriginOf(s.last_publication_handle));
  }
  void on_requested_incompatible_qos(fdds::DataReader*,
                                     const fdds::RequestedIncompatibleQosStatus& s) override {
    spdlog::debug("{} reader: incompatible QoS policy {}", sim::TopicName(topic_),
                  static_cast<int>(s.last_policy_id));
  }
  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& s) override {
    spdlog::debug("{} reader matched {} ({:+d})", sim::TopicName(topic_),
                  OriginOf(s.last_publication_handle), s.current_count_change);
    impl_->matched_writers[static_cast<int>(topic_)].store(s.current_count);
    impl_->CountMatch(&Received::matched_writers, topic_, OriginOf(s.last_publication_handle),
                      s.current_count_change);
    if (s.current_count_change < 0)
      impl_->Problem(std::string("a ") + sim::TopicName(topic_) + " writer of " +
                     OriginOf(s.last_publication_handle) + " left");
  }

 private:
  DdsTransport::Impl* impl_;
  sim::Topic topic_;
};

// Keeps the matched-reader count of one writer (read by MatchedReaders without calling Fast DDS).
class MatchCountListener : public fdds::DataWriterListener {
 public:
  MatchCountListener(DdsTransport::Impl* impl, sim::Topic topic) : impl_(impl), topic_(topic) {}
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override {
    spdlog::debug("{} writer matched {} ({:+d})", sim::TopicName(topic_),
                  OriginOf(s.last_subscription_handle), s.current_count_change);
    impl_->matched_readers[static_cast<int>(topic_)].store(s.current_count);
    impl_->CountMatch(&Received::matched_readers, topic_, OriginOf(s.last_subscription_handle),
                      s.current_count_change);
  }

 private:
  DdsTransport::Impl* impl_;
  sim::Topic topic_;
};

class ConfigListener : public fdds::DataReaderListener {
 public:
  explicit ConfigListener(DdsTransport::Impl* impl) : impl_(impl) {}
  void on_data_available(fdds::DataReader* reader) override {
    vigil_idl::MissionConfig sample;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == RC::RETCODE_OK) {
      if (!info.valid_data) continue;
      {
        std::lock_guard<std::mutex> lock(impl_->mu);
        if (!impl_->Admit(WriterOf(info), "world", "")) continue;
        auto c = ConfigFromIdl(sample);
        c.origin = OriginOf(info);
        impl_->rx.configs[c.run_id] = std::move(c);
      }
      impl_->cv.notify_all();
    }
  }

  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& s) override {
    spdlog::debug("MissionConfig reader matched {} ({:+d})", OriginOf(s.last_publication_handle),
                  s.current_count_change);
  }

 private:
  DdsTransport::Impl* impl_;
};

// Logs (debug) which readers the world's MissionConfig writer matched.
class ConfigWriterListener : public fdds::DataWriterListener {
 public:
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override {
    spdlog::debug("MissionConfig writer matched {} ({:+d})", OriginOf(s.last_subscription_handle),
                  s.current_count_change);
  }
};

class ControlListener : public fdds::DataReaderListener {
 public:
  ControlListener(DdsTransport::Impl* impl, ControlChannel channel)
      : impl_(impl), replies_(channel == ControlChannel::kReplies) {}
  void on_data_available(fdds::DataReader* reader) override {
    vigil_idl::Control sample;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == RC::RETCODE_OK) {
      if (!info.valid_data) continue;
      {
        std::lock_guard<std::mutex> lock(impl_->mu);
        // On vigil/Control "died" notes come from the launcher, every other note from the
        // world; on vigil/ControlReply only "matched" answers, each from the member it names.
        auto c = ControlFromIdl(sample);
        const auto w = impl_->writer_partition.find(WriterOf(info));
        const bool launcher = w != impl_->writer_partition.end() && w->second == kLauncher;
        const std::string from = replies_   ? c.participant
                                 : launcher ? std::string(kLauncher)
                                            : std::string("world");
        const std::string why_not = replies_ && c.event != kMatchedEvent
                                        ? "a '" + c.event + "' note on " + kControlReplyTopic
                                        : "";
        if (!impl_->Admit(WriterOf(info), from, why_not)) continue;
        c.origin = OriginOf(info);
        if (c.origin != impl_->own_origin) impl_->rx.notes.push_back(std::move(c));
      }
      impl_->cv.notify_all();
    }
  }

 private:
  DdsTransport::Impl* impl_;
  bool replies_;
};

fdds::TypeSupport TypeOf(sim::Topic t);

// The registered type name of each lock-step topic ("vigil_idl::Clock", ...).
const std::string& TypeNameOf(int t) {
  static const auto names = [] {
    std::array<std::string, sim::kTopicCount> n;
    for (int i = 0; i < sim::kTopicCount; ++i)
      n[i] = TypeOf(static_cast<sim::Topic>(i)).get_type_name();
    return n;
  }();
  return names[t];
}

// The lock-step topic named `path` ("vigil/Clock"), or -1.
int TopicIndexOf(const std::string& path) {
  for (int i = 0; i < sim::kTopicCount; ++i)
    if (TopicPath(static_cast<sim::Topic>(i)) == path) return i;
  return -1;
}

std::vector<std::int16_t> Ids(const std::vector<fdds::DataRepresentationId_t>& r) {
  std::vector<std::int16_t> ids;
  for (const auto id : r) ids.push_back(static_cast<std::int16_t>(id));
  return ids;
}

// What discovery says of a remote writer or reader (WriterProxyData, ReaderProxyData) on topic t.
template <typename ProxyData>
Received::RemoteEndpoint RemoteOf(const ProxyData& d, int t, bool writer) {
  const auto& q = d.m_qos;
  return {PrefixText(d.guid().guidPrefix),
          t,
          writer,
          d.typeName().to_string(),
          q.m_reliability.kind,
          q.m_durability.kind,
          Ids(q.representation.m_value),
          q.m_partition.size()};
}

// ProtocolMismatch (protocol_check.h) numbers the policies as Fast DDS does.
static_assert(PolicyKinds::kBestEffort == fdds::BEST_EFFORT_RELIABILITY_QOS);
static_assert(PolicyKinds::kVolatile == fdds::VOLATILE_DURABILITY_QOS &&
              PolicyKinds::kTransientLocal == fdds::TRANSIENT_LOCAL_DURABILITY_QOS &&
              PolicyKinds::kTransient == fdds::TRANSIENT_DURABILITY_QOS);
static_assert(PolicyKinds::kXcdr1 == fdds::XCDR_DATA_REPRESENTATION);

// A remote endpoint's discovery status (WriterDiscoveryInfo / ReaderDiscoveryInfo, same order).
const char* DiscoveryWord(int status) {
  static const char* const words[] = {"discovered", "changed", "removed"};
  return status >= 0 && status < 3 ? words[status] : "?";
}

// Participants that leave (a clean exit) or whose lease expires (killed, or paused for longer than
// the lease): the world drops the member it admitted with that identity, members lose their world.
class ParticipantListener : public fdds::DomainParticipantListener {
 public:
  explicit ParticipantListener(DdsTransport::Impl* impl) : impl_(impl) {}
  void on_participant_discovery(
      fdds::DomainParticipant*,
      eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using S = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    const std::string origin = PrefixText(info.info.m_guid.guidPrefix);
    if (info.status == S::DISCOVERED_PARTICIPANT) {
      const std::string name = info.info.m_participantName.to_string();
      spdlog::debug("discovered participant '{}' {}", name, origin);
      {
        std::lock_guard<std::mutex> lock(impl_->mu);
        // Until one of its writers names it by partition: a Discovery Server tells a client
        // only of the remote endpoints on topics the client has endpoints on, so a member may
        // match a reader of a participant whose writers it never hears of.
        if (!name.empty()) impl_->rx.name_of.emplace(origin, name);
        // In a secure set only a world that authenticates counts (another set's world, of
        // another CA, is discovered here too but will never send us its MissionConfig).
        if (name == "world")
          (impl_->secure ? impl_->unauthenticated_worlds : impl_->rx.worlds).insert(origin);
      }
      impl_->cv.notify_all();
    }
    if (info.status != S::REMOVED_PARTICIPANT && info.status != S::DROPPED_PARTICIPANT) return;
    {
      std::lock_guard<std::mutex> lock(impl_->mu);
      impl_->rx.gone[origin] =
          info.status == S::REMOVED_PARTICIPANT ? "left the domain" : "participant lease expired";
    }
    impl_->cv.notify_all();
  }
#if HAVE_SECURITY
  // DDS Security: a remote participant passed or failed the handshake (logged: a participant
  // that never authenticates is the usual cause of "missing: NAME" in a secure set).
  void onParticipantAuthentication(
      fdds::DomainParticipant*,
      eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    using A = eprosima::fastrtps::rtps::ParticipantAuthenticationInfo;
    const std::string origin = PrefixText(info.guid.guidPrefix);
    if (info.status == A::AUTHORIZED_PARTICIPANT) {
      spdlog::debug("authenticated {}", origin);
      std::lock_guard<std::mutex> lock(impl_->mu);
      if (impl_->unauthenticated_worlds.erase(origin)) impl_->rx.worlds.insert(origin);
    } else
      spdlog::warn("refused by DDS Security: participant {}", origin);
  }
#endif
  void on_publisher_discovery(fdds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    using S = eprosima::fastrtps::rtps::WriterDiscoveryInfo;
    const auto& names = info.info.m_qos.m_partition.names();
    spdlog::debug("writer {} of {} in '{}': {}", GuidText(info.info.guid()),
                  info.info.topicName().to_string(), names.empty() ? "" : names.front(),
                  DiscoveryWord(static_cast<int>(info.status)));
    {
      std::lock_guard<std::mutex> lock(impl_->mu);
      const std::string key = GuidText(info.info.guid());
      impl_->rx.remote_endpoints.erase(key);
      if (info.status == S::REMOVED_WRITER) {
        impl_->writer_partition.erase(key);
      } else {
        if (const int t = TopicIndexOf(info.info.topicName().to_string()); t >= 0)
          impl_->rx.remote_endpoints[key] = RemoteOf(info.info, t, true);
        // One partition, the writer's participant name; anything else fails the source check
        // and names nobody.
        impl_->writer_partition[key] =
            names.size() == 1 ? names.front() : "(" + std::to_string(names.size()) + " partitions)";
        if (names.size() == 1)
          impl_->rx.name_of[PrefixText(info.info.guid().guidPrefix)] = names.front();
      }
    }
    impl_->cv.notify_all();
  }
  void on_subscriber_discovery(fdds::DomainParticipant*,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
    using S = eprosima::fastrtps::rtps::ReaderDiscoveryInfo;
    const int t = TopicIndexOf(info.info.topicName().to_string());
    spdlog::debug("reader {} of {}: {}", GuidText(info.info.guid()),
                  info.info.topicName().to_string(), DiscoveryWord(static_cast<int>(info.status)));
    if (t < 0) return;
    std::lock_guard<std::mutex> lock(impl_->mu);
    const std::string key = GuidText(info.info.guid());
    impl_->rx.remote_endpoints.erase(key);
    if (info.status == S::REMOVED_READER) return;
    impl_->rx.remote_endpoints[key] = RemoteOf(info.info, t, false);
  }

 private:
  DdsTransport::Impl* impl_;
};

fdds::TypeSupport TypeOf(sim::Topic t) {
  switch (t) {
    case sim::Topic::kClock:
      return fdds::TypeSupport(new vigil_idl::ClockPubSubType());
    case sim::Topic::kStepDone:
      return fdds::TypeSupport(new vigil_idl::StepDonePubSubType());
    case sim::Topic::kAgentState:
      return fdds::TypeSupport(new vigil_idl::AgentStatePubSubType());
    case sim::Topic::kAgentCommand:
      return fdds::TypeSupport(new vigil_idl::AgentCommandPubSubType());
    case sim::Topic::kSensorQuery:
      return fdds::TypeSupport(new vigil_idl::SensorQueryPubSubType());
    case sim::Topic::kSensorReport:
      return fdds::TypeSupport(new vigil_idl::SensorReportPubSubType());
    case sim::Topic::kWorldState:
      return fdds::TypeSupport(new vigil_idl::WorldStatePubSubType());
    case sim::Topic::kMissionEvent:
      return fdds::TypeSupport(new vigil_idl::MissionEventPubSubType());
    case sim::Topic::kPursuitBelief:
      return fdds::TypeSupport(new vigil_idl::PursuitBeliefPubSubType());
  }
  return fdds::TypeSupport();
}

std::unique_ptr<fdds::DataReaderListener> ListenerOf(DdsTransport::Impl* impl, sim::Topic t) {
  switch (t) {
    case sim::Topic::kClock:
      return std::make_unique<SampleListener<vigil_idl::Clock>>(impl, t);
    case sim::Topic::kStepDone:
      return std::make_unique<SampleListener<vigil_idl::StepDone>>(impl, t);
    case sim::Topic::kAgentState:
      return std::make_unique<SampleListener<vigil_idl::AgentState>>(impl, t);
    case sim::Topic::kAgentCommand:
      return std::make_unique<SampleListener<vigil_idl::AgentCommand>>(impl, t);
    case sim::Topic::kSensorQuery:
      return std::make_unique<SampleListener<vigil_idl::SensorQuery>>(impl, t);
    case sim::Topic::kSensorReport:
      return std::make_unique<SampleListener<vigil_idl::SensorReport>>(impl, t);
    case sim::Topic::kWorldState:
      return std::make_unique<SampleListener<vigil_idl::WorldState>>(impl, t);
    case sim::Topic::kMissionEvent:
      return std::make_unique<SampleListener<vigil_idl::MissionEvent>>(impl, t);
    case sim::Topic::kPursuitBelief:
      return std::make_unique<SampleListener<vigil_idl::PursuitBelief>>(impl, t);
  }
  return nullptr;
}

struct WriteVisitor {
  fdds::DataWriter* w;
  const sim::Envelope& e;
  template <typename M>
  void operator()(const M& m) const {
    auto d = ToIdl(e, m);
    w->write(&d);
  }
};

}  // namespace

DdsTransport::DdsTransport(int domain, const std::string& name, const std::string& profile_file,
                           double lease_seconds, int participant_id, const Properties& security,
                           const std::vector<std::string>& initial_peers)
    : impl_(std::make_unique<Impl>()), name_(name) {
  impl_->self = name;
  if (domain < 0 || domain > 232)
    throw std::invalid_argument("domain id " + std::to_string(domain) +
                                " is out of range: use 0..232");
  if (!std::ifstream(profile_file).good())
    throw std::invalid_argument(
        "Fast DDS profile '" + profile_file +
        "' not found: pass --profile FILE (the repository ships deploy/profiles/vigil.xml)");
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(profile_file) != RC::RETCODE_OK)
    throw std::invalid_argument("Fast DDS profile '" + profile_file +
                                "' could not be loaded (is it valid Fast DDS XML?)");
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile("vigil_participant", qos) != RC::RETCODE_OK)
    throw std::invalid_argument("profile '" + profile_file +
                                "' has no participant profile 'vigil_participant'");
  qos.name(name);
  if (lease_seconds > 0) {
    // A paused process must outlive its pause: the lease follows runtime.step_timeout. The
    // announcement follows the lease (a quarter of it, as the profile's 0.5 s of 2 s): every
    // announcement goes to every port of the initial-peer range and to every participant, so at
    // 27 processes the profile's 0.5 s cost a quarter of the set's CPU per step. (A restarted
    // member's slower discovery once lost it; the join handshake now waits for it.)
    const auto duration = [](double seconds) {
      const auto ns = static_cast<std::int64_t>(seconds * 1e9);
      return eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(ns / 1000000000),
                                            static_cast<std::uint32_t>(ns % 1000000000));
    };
    auto& discovery = qos.wire_protocol().builtin.discovery_config;
    discovery.leaseDuration = duration(lease_seconds);
    discovery.leaseDuration_announcementperiod = duration(lease_seconds / 4);
  }
  if (participant_id >= 0) qos.wire_protocol().participant_id = participant_id;
  for (const auto& peer : initial_peers) {
    eprosima::fastrtps::rtps::Locator_t at;  // port 0: the well-known ports of every id
    if (!eprosima::fastrtps::rtps::IPLocator::setIPv4(at, peer))
      throw std::invalid_argument("initial peer '" + peer + "' is no IPv4 address");
    at.kind = LOCATOR_KIND_UDPv4;
    qos.wire_protocol().builtin.initialPeersList.push_back(at);
  }
  for (const auto& [key, value] : security) qos.properties().properties().emplace_back(key, value);
  impl_->secure = !security.empty();
  if (impl_->secure) {
    // A secure participant talks UDP only: with shared memory as well, Fast DDS 2.9.1 left a pair
    // of participants unauthenticated for good in most 11-process start-ups here (their
    // handshake never completed); over UDP alone every one completed, at the same cost per step
    // (docs/security.md, "Why secure sets do not use shared memory").
    auto& user = qos.transport().user_transports;
    const auto is_shm = [](const auto& d) {
      return std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(d) !=
             nullptr;
    };
    if (std::any_of(user.begin(), user.end(), [&](const auto& d) { return !is_shm(d); }))
      user.erase(std::remove_if(user.begin(), user.end(), is_shm), user.end());
  }
  impl_->participant_listener = std::make_unique<ParticipantListener>(impl_.get());
  impl_->participant =
      factory->create_participant(static_cast<fdds::DomainId_t>(domain), qos,
                                  impl_->participant_listener.get(), fdds::StatusMask::none());
  if (impl_->participant == nullptr && !security.empty())
    throw std::invalid_argument(
        "DDS Security refused this participant's files (Fast DDS printed why above); check them "
        "with `vigil security check DIR " +
        name + "`");
  if (impl_->participant == nullptr)
    throw std::runtime_error("cannot create a DDS participant on domain " + std::to_string(domain) +
                             " (check the profile's transports; leftover /dev/shm/fastrtps_* files "
                             "can be removed with `fastdds shm clean`)");
  // Every writer publishes in one partition, its participant's name; readers take every
  // partition and check that a sample's source stamp is its writer's partition (docs/protocol.md).
  fdds::PublisherQos pub_qos = fdds::PUBLISHER_QOS_DEFAULT;
  pub_qos.partition().push_back(name.c_str());
  impl_->publisher = impl_->participant->create_publisher(pub_qos);
  fdds::SubscriberQos sub_qos = fdds::SUBSCRIBER_QOS_DEFAULT;
  sub_qos.partition().push_back("*");
  impl_->subscriber = impl_->participant->create_subscriber(sub_qos);
  if (impl_->publisher == nullptr || impl_->subscriber == nullptr)
    throw std::runtime_error("cannot publish in partition '" + name +
                             "' or read every partition (refused by access control?)");
  for (int t = 0; t < sim::kTopicCount; ++t) {
    auto type = TypeOf(static_cast<sim::Topic>(t));
    type.register_type(impl_->participant);
    impl_->topics[t] = impl_->participant->create_topic(
        TopicPath(static_cast<sim::Topic>(t)), type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  }
  fdds::TypeSupport config_type(new vigil_idl::MissionConfigPubSubType());
  config_type.register_type(impl_->participant);
  impl_->config_topic = impl_->participant->create_topic(kConfigTopic, config_type.get_type_name(),
                                                         fdds::TOPIC_QOS_DEFAULT);
  fdds::TypeSupport control_type(new vigil_idl::ControlPubSubType());
  control_type.register_type(impl_->participant);
  for (int c = 0; c < 2; ++c)
    impl_->control_topic[c] =
        impl_->participant->create_topic(c == 0 ? kControlTopic : kControlReplyTopic,
                                         control_type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  impl_->own_origin = PrefixText(impl_->participant->guid().guidPrefix);
}

std::string DdsTransport::Origin() const { return impl_->own_origin; }

void DdsTransport::SetReaderProfile(const std::string& profile) { impl_->reader_profile = profile; }

void DdsTransport::CreateControl(bool write, bool read, ControlChannel channel) {
  const int c = static_cast<int>(channel);
  if (write && impl_->control_writer[c] == nullptr) {
    impl_->control_writer[c] = impl_->publisher->create_datawriter_with_profile(
        impl_->control_topic[c], "vigil_control_writer");
    if (impl_->control_writer[c] == nullptr)
      throw std::runtime_error("profile lacks 'vigil_control_writer'");
  }
  if (read && impl_->control_reader[c] == nullptr) {
    auto l = std::make_unique<ControlListener>(impl_.get(), channel);
    impl_->control_reader[c] = impl_->subscriber->create_datareader_with_profile(
        impl_->control_topic[c], "vigil_control_reader", l.get());
    if (impl_->control_reader[c] == nullptr)
      throw std::runtime_error("profile lacks 'vigil_control_reader'");
    impl_->listeners.push_back(std::move(l));
  }
}

void DdsTransport::PublishControl(const ControlNote& note, ControlChannel channel) {
  auto* w = impl_->control_writer[static_cast<int>(channel)];
  if (w == nullptr)
    throw std::logic_error(
        std::string("no ") +
        (channel == ControlChannel::kNotes ? kControlTopic : kControlReplyTopic) + " writer");
  auto d = ControlToIdl(note);
  w->write(&d);
}

DdsTransport::~DdsTransport() {
  if (impl_->participant != nullptr) {
    impl_->participant->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(impl_->participant);
  }
}

void DdsTransport::SubscribeConfig() {
  auto l = std::make_unique<ConfigListener>(impl_.get());
  impl_->config_reader = impl_->subscriber->create_datareader_with_profile(
      impl_->config_topic, "vigil_config_reader", l.get());
  if (impl_->config_reader == nullptr)
    throw std::runtime_error("profile lacks 'vigil_config_reader'");
  impl_->listeners.push_back(std::move(l));
}

void DdsTransport::PublishConfig(const RunConfig& config, const sim::MissionSpec& spec) {
  impl_->writer_listeners.push_back(std::make_unique<ConfigWriterListener>());
  impl_->config_writer = impl_->publisher->create_datawriter_with_profile(
      impl_->config_topic, "vigil_config_writer", impl_->writer_listeners.back().get());
  if (impl_->config_writer == nullptr)
    throw std::runtime_error("profile lacks 'vigil_config_writer'");
  auto d = ConfigToIdl(config, spec);
  impl_->config_writer->write(&d);
}

void DdsTransport::CreateEndpoints(const std::vector<sim::Topic>& pubs,
                                   const std::vector<sim::Topic>& subs) {
  for (auto t : pubs) {
    const int i = static_cast<int>(t);
    if (impl_->writers.count(i)) continue;
    auto l = std::make_unique<MatchCountListener>(impl_.get(), t);
    impl_->writers[i] = impl_->publisher->create_datawriter_with_profile(
        impl_->topics[i], "vigil_writer", l.get(), fdds::StatusMask::publication_matched());
    if (impl_->writers[i] == nullptr) throw std::runtime_error("profile lacks 'vigil_writer'");
    impl_->writes[i] = true;
    impl_->writer_listeners.push_back(std::move(l));
  }
  for (auto t : subs) {
    const int i = static_cast<int>(t);
    if (impl_->readers.count(i)) continue;
    auto l = ListenerOf(impl_.get(), t);
    fdds::Subscriber* subscriber = impl_->subscriber;
    if (const auto only = impl_->reader_partitions.find(i);
        only != impl_->reader_partitions.end()) {
      fdds::SubscriberQos qos = fdds::SUBSCRIBER_QOS_DEFAULT;
      for (const auto& n : only->second) qos.partition().push_back(n.c_str());
      if (only->second.empty()) qos.partition().push_back("(none)");  // no other writer
      subscriber = impl_->participant->create_subscriber(qos);
      if (subscriber == nullptr)
        throw std::runtime_error(std::string("cannot read ") + sim::TopicName(t) +
                                 " from the partitions of its other writers");
    }
    impl_->readers[i] = subscriber->create_datareader_with_profile(impl_->topics[i],
                                                                   impl_->reader_profile, l.get());
    if (impl_->readers[i] == nullptr)
      throw std::runtime_error("profile lacks '" + impl_->reader_profile + "'");
    impl_->reader_durability[i] = impl_->readers[i]->get_qos().durability().kind;
    impl_->reads[i] = true;
    impl_->listeners.push_back(std::move(l));
  }
}

void DdsTransport::ReadOnlyFrom(sim::Topic t, const std::vector<std::string>& names) {
  impl_->reader_partitions[static_cast<int>(t)] = names;
}

void DdsTransport::Publish(const sim::Envelope& e) {
  const auto it = impl_->writers.find(static_cast<int>(e.topic()));
  if (it == impl_->writers.end())
    throw std::logic_error(std::string("no writer for ") + sim::TopicName(e.topic()));
  std::visit(WriteVisitor{it->second, e}, e.payload);
}

void DdsTransport::Loopback(const sim::Envelope& e) {
  bool wake = false;
  {
    std::unique_lock<std::mutex> lock(impl_->mu);
    impl_->rx.by_step[e.step].push_back(e);
    impl_->rx.by_step[e.step].back().origin = impl_->own_origin;
    // Within a step (the caller's own thread or a listener's, ListenerSteps::busy) the thread
    // that runs it looks at the waiter afterwards.
    if (!impl_->steps.busy()) wake = impl_->AfterStore(lock);
  }
  if (wake) impl_->cv.notify_all();
}

std::string DdsTransport::Incompatible(const Received& rx) const {
  std::string text;
  for (const auto& [guid, e] : rx.remote_endpoints) {
    if (!(e.writer ? impl_->reads[e.topic] : impl_->writes[e.topic]).load()) continue;
    const std::string what =
        ProtocolMismatch(e, TypeNameOf(e.topic), impl_->reader_durability[e.topic]);
    if (what.empty()) continue;
    const auto n = rx.name_of.find(e.origin);
    text += (text.empty() ? "" : "; ") + (n != rx.name_of.end() ? n->second : e.origin) + "'s " +
            (e.writer ? "writer of " : "reader of ") + TopicPath(static_cast<sim::Topic>(e.topic)) +
            ": " + what;
  }
  return text;
}

std::set<std::string> Received::MatchedNames(sim::Topic t, bool readers) const {
  std::set<std::string> names;
  for (const auto& [origin, n] : (readers ? matched_readers : matched_writers)[static_cast<int>(t)])
    if (const auto it = name_of.find(origin); it != name_of.end()) names.insert(it->second);
  return names;
}

int DdsTransport::MatchedReaders(sim::Topic t) const {
  if (!impl_->writers.count(static_cast<int>(t))) return -1;
  return impl_->matched_readers[static_cast<int>(t)].load();
}

int DdsTransport::MatchedWriters(sim::Topic t) const {
  if (!impl_->readers.count(static_cast<int>(t))) return -1;
  return impl_->matched_writers[static_cast<int>(t)].load();
}

void DdsTransport::Flush(double seconds) {
  // One deadline for all writers (not `seconds` each).
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  auto wait = [&](fdds::DataWriter* w) {
    const double left =
        std::chrono::duration<double>(until - std::chrono::steady_clock::now()).count();
    if (left <= 0.0) return;
    const auto ns = static_cast<std::int64_t>(left * 1e9);
    w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(
        static_cast<std::int32_t>(ns / 1000000000), static_cast<std::uint32_t>(ns % 1000000000)));
  };
  for (auto& [t, w] : impl_->writers) wait(w);
  if (impl_->config_writer) wait(impl_->config_writer);
}

bool DdsTransport::Wait(const std::function<bool(Received&)>& ready, double seconds,
                        const std::atomic<bool>* stop, const StepOffer<Received>* offer) {
  return impl_->Wait(ready, seconds, stop, offer);
}

bool DdsTransport::Leave(std::unique_ptr<DdsTransport> transport, double seconds) {
  if (!transport) return true;
  auto done = std::make_shared<std::atomic<bool>>(false);
  std::thread([t = std::move(transport), done]() mutable {
    t.reset();
    done->store(true);
  }).detach();
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!done->load() && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (!done->load())
    spdlog::warn("leaving the DDS domain took more than {} s (a Fast DDS teardown hang)", seconds);
  return done->load();
}

void DdsTransport::With(const std::function<void(Received&)>& f) {
  std::lock_guard<std::mutex> lock(impl_->mu);
  f(impl_->rx);
}

}  // namespace vigil::ddsbus
