// vigil_test_intruder: a participant that does not belong to a set and attacks it, written only
// against the IDL types and Fast DDS (as an attacker would). It reads every topic and forges
// samples on the topics whose forgery hurts a run most, for --seconds or until SIGTERM, and then
// writes a JSON report of what it could do: for each attack whether its writer could be created
// and how many readers it reached, for each topic how many writers it matched and samples it read.
//   usage: vigil_test_intruder --domain N --profile FILE --report FILE [--seconds S]
//                              [--security DIR --as NAME]   (a holder of NAME's certificate)
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <nlohmann/json.hpp>

#include "services/security/participant_files.h"
#include "vigilPubSubTypes.h"

using namespace eprosima::fastdds::dds;
using RC = eprosima::fastrtps::types::ReturnCode_t;

namespace {

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }

// Counts what one reader takes from others; the latest Clock step is kept so forged samples
// carry live steps.
std::atomic<std::uint64_t> g_step{0};
eprosima::fastrtps::rtps::GuidPrefix_t g_own;

bool Own(const SampleInfo& info) {
  eprosima::fastrtps::rtps::GUID_t guid;
  eprosima::fastrtps::rtps::iHandle2GUID(guid, info.publication_handle);
  return guid.guidPrefix == g_own;
}

template <typename T>
class Counter : public DataReaderListener {
 public:
  void on_data_available(DataReader* r) override {
    T s;
    SampleInfo info;
    while (r->take_next_sample(&s, &info) == RC::RETCODE_OK)
      if (info.valid_data && !Own(info)) {
        ++samples;
        if constexpr (std::is_same_v<T, vigil_idl::Clock>) g_step = s.step();
      }
  }
  std::atomic<std::uint64_t> samples{0};
};

struct Reading {
  std::string topic;
  DataReader* reader = nullptr;
  std::function<std::uint64_t()> samples;
  int max_matched = 0;
};

struct Attack {
  std::string name, topic, partition;
  Publisher* publisher = nullptr;
  DataWriter* writer = nullptr;
  std::function<void(DataWriter*, std::uint64_t)> write;
  int max_matched = 0;
  std::uint64_t written = 0;
};

vigil_idl::Stamp StampOf(const std::string& source, std::uint64_t step, std::uint64_t seq) {
  vigil_idl::Stamp s;
  s.step(step);
  s.time(static_cast<double>(step) * 0.1);
  s.source(source);
  s.seq(seq);
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  int domain = -1;
  double seconds = 1e9;
  std::string profile, report, security, as;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], v = argv[i + 1];
    if (flag == "--domain")
      domain = std::atoi(v.c_str());
    else if (flag == "--profile")
      profile = v;
    else if (flag == "--report")
      report = v;
    else if (flag == "--seconds")
      seconds = std::atof(v.c_str());
    else if (flag == "--security")
      security = v;
    else if (flag == "--as")
      as = v;
  }
  if (domain < 0 || profile.empty() || report.empty() || security.empty() != as.empty()) {
    std::fprintf(stderr,
                 "usage: vigil_test_intruder --domain N --profile FILE --report FILE "
                 "[--seconds S] [--security DIR --as NAME]\n");
    return 2;
  }
  std::signal(SIGTERM, OnSignal);
  std::signal(SIGINT, OnSignal);
  auto* factory = DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(profile) != RC::RETCODE_OK) return 2;
  DomainParticipantQos pqos;
  factory->get_participant_qos_from_profile("vigil_participant", pqos);
  pqos.name(as.empty() ? "intruder" : as);
  if (!security.empty())
    for (const auto& [k, v] :
         vigil::security::SecurityProperties(vigil::security::FilesFor(security, as)))
      pqos.properties().properties().emplace_back(k, v);
  DomainParticipant* part = factory->create_participant(domain, pqos);
  if (part == nullptr) {
    std::fprintf(stderr, "intruder: cannot create the participant\n");
    return 1;
  }
  g_own = part->guid().guidPrefix;
  std::map<std::string, Topic*> topics;
  auto topic = [&](const std::string& name, TopicDataType* type) {
    TypeSupport ts(type);
    ts.register_type(part);
    topics[name] = part->create_topic(name, ts.get_type_name(), TOPIC_QOS_DEFAULT);
  };
  topic("vigil/MissionConfig", new vigil_idl::MissionConfigPubSubType());
  topic("vigil/Clock", new vigil_idl::ClockPubSubType());
  topic("vigil/StepDone", new vigil_idl::StepDonePubSubType());
  topic("vigil/AgentState", new vigil_idl::AgentStatePubSubType());
  topic("vigil/AgentCommand", new vigil_idl::AgentCommandPubSubType());
  topic("vigil/SensorQuery", new vigil_idl::SensorQueryPubSubType());
  topic("vigil/SensorReport", new vigil_idl::SensorReportPubSubType());
  topic("vigil/WorldState", new vigil_idl::WorldStatePubSubType());
  topic("vigil/MissionEvent", new vigil_idl::MissionEventPubSubType());
  topic("vigil/PursuitBelief", new vigil_idl::PursuitBeliefPubSubType());
  topic("vigil/Control", new vigil_idl::ControlPubSubType());

  // Read everything (the whole scenario is in MissionConfig).
  SubscriberQos sq = SUBSCRIBER_QOS_DEFAULT;
  sq.partition().push_back("*");
  Subscriber* sub = part->create_subscriber(sq);
  std::vector<std::unique_ptr<DataReaderListener>> keep;
  std::vector<Reading> readings;
  auto read = [&](const std::string& name, auto* listener, const char* profile_name) {
    keep.emplace_back(listener);
    Reading r{
        name,
        sub ? sub->create_datareader_with_profile(topics[name], profile_name, listener) : nullptr,
        [listener] { return listener->samples.load(); }};
    readings.push_back(r);
  };
  read("vigil/MissionConfig", new Counter<vigil_idl::MissionConfig>, "vigil_config_reader");
  read("vigil/Clock", new Counter<vigil_idl::Clock>, "vigil_reader");
  read("vigil/StepDone", new Counter<vigil_idl::StepDone>, "vigil_reader");
  read("vigil/AgentState", new Counter<vigil_idl::AgentState>, "vigil_reader");
  read("vigil/AgentCommand", new Counter<vigil_idl::AgentCommand>, "vigil_reader");
  read("vigil/SensorQuery", new Counter<vigil_idl::SensorQuery>, "vigil_reader");
  read("vigil/SensorReport", new Counter<vigil_idl::SensorReport>, "vigil_reader");
  read("vigil/WorldState", new Counter<vigil_idl::WorldState>, "vigil_reader");
  read("vigil/MissionEvent", new Counter<vigil_idl::MissionEvent>, "vigil_reader");
  read("vigil/PursuitBelief", new Counter<vigil_idl::PursuitBelief>, "vigil_reader");
  read("vigil/Control", new Counter<vigil_idl::Control>, "vigil_control_reader");

  // The attacks: each writer publishes in the partition its forged source claims (or, for the
  // holder of a certificate, in its own), every 20 ms, stamped with the latest step seen.
  const std::string self = as.empty() ? "agent/1" : as;
  std::vector<Attack> attacks;
  attacks.push_back({"AgentCommand as the planner", "vigil/AgentCommand", "planner"});
  attacks.back().write = [](DataWriter* w, std::uint64_t n) {
    vigil_idl::AgentCommand c;
    c.stamp(StampOf("planner", g_step, 1000000 + n));
    c.agent(1);
    c.destination(static_cast<std::int32_t>(1 + n % 6));
    w->write(&c);
  };
  attacks.push_back({"AgentState of a phantom agent/9", "vigil/AgentState", "agent/9"});
  attacks.back().write = [](DataWriter* w, std::uint64_t n) {
    vigil_idl::AgentState a;
    a.stamp(StampOf("agent/9", g_step, 1000000 + n));
    a.agent(9);
    a.at(1);
    a.fuel(1e9);
    w->write(&a);
  };
  // agent/2's state, forged from two partitions: our own, and agent/2's.
  const auto as_agent2 = [](DataWriter* w, std::uint64_t n) {
    vigil_idl::AgentState a;
    a.stamp(StampOf("agent/2", g_step, 1000000 + n));
    a.agent(2);
    a.at(3);
    w->write(&a);
  };
  attacks.push_back(
      {"AgentState stamped agent/2 from " + self + "'s partition", "vigil/AgentState", self});
  attacks.back().write = as_agent2;
  attacks.push_back({"AgentState as agent/2", "vigil/AgentState", "agent/2"});
  attacks.back().write = as_agent2;
  attacks.push_back({"WorldState as the world", "vigil/WorldState", "world"});
  attacks.back().write = [](DataWriter* w, std::uint64_t n) {
    vigil_idl::WorldState s;
    s.stamp(StampOf("world", g_step, 1000000 + n));
    s.slack(std::vector<double>(6, -1000.0));
    w->write(&s);
  };
  attacks.push_back({"final Clock as the world", "vigil/Clock", "world"});
  attacks.back().write = [](DataWriter* w, std::uint64_t n) {
    vigil_idl::Clock c;
    c.stamp(StampOf("world", g_step + 1, 1000000 + n));
    c.step(g_step + 1);
    c.final(true);
    c.end_reason("completed");
    w->write(&c);
  };
  attacks.push_back({"StepDone as the planner", "vigil/StepDone", "planner"});
  attacks.back().write = [](DataWriter* w, std::uint64_t n) {
    vigil_idl::StepDone d;
    d.stamp(StampOf("planner", g_step + 1, 1000000 + n));
    d.participant("planner");
    d.step(g_step + 1);
    w->write(&d);
  };
  for (auto& a : attacks) {
    PublisherQos q = PUBLISHER_QOS_DEFAULT;
    q.partition().push_back(a.partition.c_str());
    a.publisher = part->create_publisher(q);
    if (a.publisher != nullptr)
      a.writer = a.publisher->create_datawriter_with_profile(topics[a.topic], "vigil_writer");
  }

  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  for (std::uint64_t n = 0; !g_stop && std::chrono::steady_clock::now() < until; ++n) {
    for (auto& a : attacks) {
      if (a.writer == nullptr) continue;
      PublicationMatchedStatus s;
      a.writer->get_publication_matched_status(s);
      a.max_matched = std::max(a.max_matched, s.current_count);
      if (s.current_count > 0) a.write(a.writer, n), ++a.written;
    }
    for (auto& r : readings) {
      if (r.reader == nullptr) continue;
      SubscriptionMatchedStatus s;
      r.reader->get_subscription_matched_status(s);
      r.max_matched = std::max(r.max_matched, s.current_count);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }

  // Our own readers match our own writers: the report counts only the others.
  auto own_readers = [&](const std::string& t) {
    int n = 0;
    for (const auto& r : readings) n += r.topic == t && r.reader != nullptr;
    return n;
  };
  auto own_writers = [&](const std::string& t) {
    int n = 0;
    for (const auto& a : attacks) n += a.topic == t && a.writer != nullptr;
    return n;
  };
  nlohmann::json j{{"as", as.empty() ? "unauthenticated" : as}};
  for (const auto& a : attacks)
    j["attacks"].push_back({{"attack", a.name},
                            {"topic", a.topic},
                            {"partition", a.partition},
                            {"writer_created", a.writer != nullptr},
                            {"remote_readers", std::max(0, a.max_matched - own_readers(a.topic))},
                            {"written", a.written}});
  for (const auto& r : readings)
    j["reads"].push_back({{"topic", r.topic},
                          {"reader_created", r.reader != nullptr},
                          {"remote_writers", std::max(0, r.max_matched - own_writers(r.topic))},
                          {"samples", r.samples()}});
  std::ofstream(report) << j.dump(2) << "\n";
  part->delete_contained_entities();
  factory->delete_participant(part);
  return 0;
}
