// An external mobile agent for a vigil process set: it takes the place of "agent/ID" and follows
// the lock-step protocol of docs/protocol.md (version 5), in either mission (visitation, pursuit).
// Central variant: it flies where the planner sends it, with only the IDL-generated types and
// Fast DDS. Decentralized variant: it must decide exactly as its teammates do, so it runs vigil's
// own agent and Coordinator on what it reads (vigil_decider.h).
//   usage: vigil_external_agent --id ID [--domain N] [--profile deploy/profiles/vigil.xml]
//                               [--security DIR] [--timeout SECONDS]
// --timeout: how long to wait for the MissionConfig and for every endpoint to match (default 60;
// a secure set on a loaded machine can take longer than that to authenticate everyone).
// --security DIR: join a secure set with the files `vigil security init ... --external agent/ID`
// wrote to DIR (ca_cert.pem, cert.pem, key.pem, governance.p7s, permissions.p7s).
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <functional>
#include <future>
#include <map>
#include <memory>
#include <mutex>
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

#include "tools/external_agent_example/vigil_decider.h"
#include "vigilPubSubTypes.h"

using namespace eprosima::fastdds::dds;
using RC = eprosima::fastrtps::types::ReturnCode_t;

namespace {

volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }

const std::uint64_t kReady = ~std::uint64_t{0};
enum {
  kAgentStateTopic = 2,
  kAgentCommandTopic = 3,
  kSensorQueryTopic = 4,
  kSensorReportTopic = 5,
  kMissionEventTopic = 7,
  kStepDoneTopic = 1,
  kTopics = 9  // protocol 4: Clock, StepDone, ..., MissionEvent, PursuitBelief
};
// 5 added the join handshake on vigil/Control, which external participants are not asked to answer.
const std::uint32_t kProtocol = 7;

// What the readers received, guarded by one mutex.
struct Inbox {
  std::mutex mu;
  std::condition_variable cv;
  bool has_config = false;
  vigil_idl::MissionConfig config;
  std::map<std::uint64_t, vigil_idl::Clock> clocks;
  std::map<std::uint64_t, std::vector<vigil_idl::AgentCommand>> commands;  // by step
  std::unique_ptr<external::VigilDecider> decider;                         // decentralized only
};

// Decentralized: a sample the Coordinator replica reads (called by a listener, inbox lock held).
void Feed(Inbox& b, vigil::sim::Envelope e) {
  if (b.decider) b.decider->Add(std::move(e));
}

template <typename T, typename F>
class Listener : public DataReaderListener {
 public:
  Listener(Inbox* in, F f) : in_(in), f_(f) {}
  void on_data_available(DataReader* r) override {
    T s;
    SampleInfo info;
    while (r->take_next_sample(&s, &info) == RC::RETCODE_OK) {
      if (!info.valid_data) continue;
      std::lock_guard<std::mutex> lock(in_->mu);
      f_(*in_, s);
      in_->cv.notify_all();
    }
  }

 private:
  Inbox* in_;
  F f_;
};
template <typename T, typename F>
Listener<T, F>* MakeListener(Inbox* in, F f) {
  return new Listener<T, F>(in, f);
}

bool Wait(Inbox& in, double seconds, const std::function<bool()>& ready) {
  std::unique_lock<std::mutex> lock(in.mu);
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!ready()) {
    if (g_stop || std::chrono::steady_clock::now() > until) return false;
    in.cv.wait_for(lock, std::chrono::milliseconds(20));
  }
  return true;
}

bool Poll(double seconds, const std::function<bool()>& ready) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!ready()) {
    if (g_stop || std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

int Matched(DataWriter* w) {
  PublicationMatchedStatus s;
  w->get_publication_matched_status(s);
  return s.current_count;
}
int Matched(DataReader* r) {
  SubscriptionMatchedStatus s;
  r->get_subscription_matched_status(s);
  return s.current_count;
}

}  // namespace

int main(int argc, char** argv) {
  int domain = 17;
  unsigned id = 0;
  std::string profile = "deploy/profiles/vigil.xml";
  std::string security;
  double timeout = 60;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--domain"))
      domain = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--id"))
      id = static_cast<unsigned>(std::atoi(argv[i + 1]));
    else if (!std::strcmp(argv[i], "--profile"))
      profile = argv[i + 1];
    else if (!std::strcmp(argv[i], "--security"))
      security = argv[i + 1];
    else if (!std::strcmp(argv[i], "--timeout"))
      timeout = std::atof(argv[i + 1]);
  }
  if (id == 0 || !(timeout > 0)) {
    std::fprintf(stderr,
                 "usage: vigil_external_agent --id ID [--domain N] [--profile FILE] "
                 "[--security DIR] [--timeout SECONDS > 0]\n");
    return 2;
  }
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  const std::string me = "agent/" + std::to_string(id);

  auto* factory = DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(profile) != RC::RETCODE_OK) {
    std::fprintf(stderr, "%s: cannot load profile %s\n", me.c_str(), profile.c_str());
    return 2;
  }
  DomainParticipantQos pqos;
  factory->get_participant_qos_from_profile("vigil_participant", pqos);
  pqos.name(me);
  if (!security.empty()) {
    // DDS Security: the builtin plugins, with this agent's identity and permissions.
    const std::string f = "file://" + security + "/";
    auto& props = pqos.properties().properties();
    props.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
    props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", f + "ca_cert.pem");
    props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", f + "cert.pem");
    props.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", f + "key.pem");
    props.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
    props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca",
                       f + "ca_cert.pem");
    props.emplace_back("dds.sec.access.builtin.Access-Permissions.governance",
                       f + "governance.p7s");
    props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions",
                       f + "permissions.p7s");
    props.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  }
  DomainParticipant* part = factory->create_participant(domain, pqos);
  if (part == nullptr) {
    std::fprintf(stderr, "%s: cannot create the participant%s\n", me.c_str(),
                 security.empty() ? "" : " (DDS Security refused the files in --security)");
    return 1;
  }
  // Everything after the participant exists runs in `run`, so that every way out of it (an error
  // included) deletes the participant before exit: leaving it to static destructors crashes.
  std::unique_ptr<DataReaderListener> l_config, l_clock, l_cmd, l_state, l_report, l_event;
  auto run = [&]() -> int {
    // Protocol 3: our writers publish in the partition named like us (readers check every sample's
    // source stamp against it; in a secure set our permissions allow only that partition); we read
    // every partition.
    PublisherQos pub_qos = PUBLISHER_QOS_DEFAULT;
    pub_qos.partition().push_back(me.c_str());
    Publisher* pub = part->create_publisher(pub_qos);
    SubscriberQos sub_qos = SUBSCRIBER_QOS_DEFAULT;
    sub_qos.partition().push_back("*");
    Subscriber* sub = part->create_subscriber(sub_qos);
    if (pub == nullptr || sub == nullptr) return 1;
    auto topic = [&](const char* name, TopicDataType* t) {
      TypeSupport ts(t);
      ts.register_type(part);
      return part->create_topic(name, ts.get_type_name(), TOPIC_QOS_DEFAULT);
    };
    Topic* t_config = topic("vigil/MissionConfig", new vigil_idl::MissionConfigPubSubType());
    Topic* t_clock = topic("vigil/Clock", new vigil_idl::ClockPubSubType());
    Topic* t_done = topic("vigil/StepDone", new vigil_idl::StepDonePubSubType());
    Topic* t_state = topic("vigil/AgentState", new vigil_idl::AgentStatePubSubType());
    Topic* t_cmd = topic("vigil/AgentCommand", new vigil_idl::AgentCommandPubSubType());
    Topic* t_query = topic("vigil/SensorQuery", new vigil_idl::SensorQueryPubSubType());
    Topic* t_report = topic("vigil/SensorReport", new vigil_idl::SensorReportPubSubType());
    Topic* t_event = topic("vigil/MissionEvent", new vigil_idl::MissionEventPubSubType());

    Inbox in;
    l_config.reset(MakeListener<vigil_idl::MissionConfig>(
        &in, [](Inbox& b, const vigil_idl::MissionConfig& c) {
          if (!b.has_config) b.config = c, b.has_config = true;
        }));
    l_clock.reset(MakeListener<vigil_idl::Clock>(
        &in, [](Inbox& b, const vigil_idl::Clock& c) { b.clocks[c.step()] = c; }));
    l_cmd.reset(
        MakeListener<vigil_idl::AgentCommand>(&in, [](Inbox& b, const vigil_idl::AgentCommand& c) {
          b.commands[c.stamp().step()].push_back(c);
        }));
    DataReader* r_config =
        sub->create_datareader_with_profile(t_config, "vigil_config_reader", l_config.get());
    if (!Wait(in, timeout, [&] { return in.has_config; })) {
      std::fprintf(stderr,
                   "%s: no MissionConfig on domain %d within %g s (is the world running?)\n",
                   me.c_str(), domain, timeout);
      return 1;
    }
    vigil_idl::MissionConfig cfg;
    {
      std::lock_guard<std::mutex> lock(in.mu);
      cfg = in.config;
    }
    if (cfg.protocol_version() != kProtocol) {
      std::fprintf(stderr, "%s: the world speaks protocol %u; this example speaks %u\n", me.c_str(),
                   cfg.protocol_version(), kProtocol);
      return 2;
    }
    const vigil_idl::MobileConfig* mine = nullptr;
    for (const auto& m : cfg.mobile())
      if (m.id() == id) mine = &m;
    const bool decentralized = cfg.variant() == "decentralized";
    if (mine == nullptr || (!decentralized && cfg.variant() != "central")) {
      std::fprintf(stderr, "%s: the run has no mobile agent %u or its variant '%s' is unknown\n",
                   me.c_str(), id, cfg.variant().c_str());
      return 2;
    }
    if (decentralized) {
      try {
        std::lock_guard<std::mutex> lock(in.mu);
        in.decider = std::make_unique<external::VigilDecider>(cfg, id);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: cannot read the run's scenario: %s\n", me.c_str(), e.what());
        return 2;
      }
    }
    std::map<int, std::pair<double, double>> node;  // id -> position; 0 = base
    node[0] = {cfg.base_x(), cfg.base_y()};
    for (const auto& s : cfg.stationary()) node[static_cast<int>(s.id())] = {s.x(), s.y()};
    constexpr int kDepotNodes = 1000000;  // a priced depot is node 1000000 + its id (protocol 6)
    for (const auto& d : cfg.depots())
      node[kDepotNodes + static_cast<int>(d.id())] = {d.x(), d.y()};
    int sensors = 0;
    for (const auto& p : cfg.participants()) sensors += p.rfind("sensor/", 0) == 0;

    DataReader* r_clock =
        sub->create_datareader_with_profile(t_clock, "vigil_reader", l_clock.get());
    // Central: the planner's commands. Decentralized: what the Coordinator replica reads.
    DataReader* r_cmd = nullptr;
    std::vector<std::pair<DataReader*, int>> r_team;  // reader, writers it needs
    const int agents = static_cast<int>(cfg.mobile().size());
    if (!decentralized) {
      r_cmd = sub->create_datareader_with_profile(t_cmd, "vigil_reader", l_cmd.get());
    } else {
      l_state.reset(MakeListener<vigil_idl::AgentState>(
          &in,
          [](Inbox& b, const vigil_idl::AgentState& x) { Feed(b, vigil::ddsbus::FromIdl(x)); }));
      l_report.reset(MakeListener<vigil_idl::SensorReport>(
          &in,
          [](Inbox& b, const vigil_idl::SensorReport& x) { Feed(b, vigil::ddsbus::FromIdl(x)); }));
      l_event.reset(MakeListener<vigil_idl::MissionEvent>(
          &in,
          [](Inbox& b, const vigil_idl::MissionEvent& x) { Feed(b, vigil::ddsbus::FromIdl(x)); }));
      for (const auto t : in.decider->Reads()) {
        const int i = static_cast<int>(t);
        if (i == kAgentStateTopic)
          r_team.emplace_back(
              sub->create_datareader_with_profile(t_state, "vigil_reader", l_state.get()),
              agents - 1);
        else if (i == kSensorReportTopic)
          r_team.emplace_back(
              sub->create_datareader_with_profile(t_report, "vigil_reader", l_report.get()),
              sensors);
        else if (i == kMissionEventTopic)
          r_team.emplace_back(
              sub->create_datareader_with_profile(t_event, "vigil_reader", l_event.get()), 1);
      }
    }
    DataWriter* w_state = pub->create_datawriter_with_profile(t_state, "vigil_writer");
    DataWriter* w_query = pub->create_datawriter_with_profile(t_query, "vigil_writer");
    DataWriter* w_done = pub->create_datawriter_with_profile(t_done, "vigil_writer");
    // Matching: world + planner + logger read AgentState (decentralized: world, logger and the
    // other agents); sensors + logger read SensorQuery; the world alone reads StepDone.
    // Polled without the inbox lock: Fast DDS calls our listeners (which take that lock) with its
    // own locks held, so calling a status getter under the inbox lock can deadlock.
    // Matched so far against what is needed, one entry per endpoint.
    const auto matching = [&] {
      std::vector<std::pair<int, int>> v{{Matched(w_state), decentralized ? agents + 1 : 3},
                                         {Matched(w_query), sensors + 1},
                                         {Matched(w_done), 1},
                                         {Matched(r_clock), 1}};
      if (r_cmd != nullptr) v.emplace_back(Matched(r_cmd), 1);
      for (const auto& [r, need] : r_team) v.emplace_back(Matched(r), need);
      return v;
    };
    const bool matched = Poll(timeout, [&] {
      for (const auto& [have, need] : matching())
        if (have < need) return false;
      return true;
    });
    if (!matched) {
      const char* names[] = {
          "AgentState readers",
          "SensorQuery readers",
          "StepDone readers",
          "Clock writers",
          decentralized ? "writers of a topic the Coordinator reads" : "AgentCommand writers",
          "writers of a topic the Coordinator reads",
          "writers of a topic the Coordinator reads"};
      std::string missing;
      const auto now = matching();
      for (std::size_t i = 0; i < now.size(); ++i)
        if (now[i].first < now[i].second)
          missing += std::string(missing.empty() ? "" : ", ") + names[i] + " " +
                     std::to_string(now[i].first) + "/" + std::to_string(now[i].second);
      std::fprintf(stderr, "%s: endpoints did not match within %g s (matched/needed: %s)\n",
                   me.c_str(), timeout, missing.c_str());
      return 1;
    }
    std::uint64_t seq = 0;
    auto stamp = [&](vigil_idl::Stamp& s, std::uint64_t step) {
      s.step(step), s.time(static_cast<double>(step) * cfg.step()), s.source(me), s.seq(seq++);
      s.wall_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(
                    std::chrono::system_clock::now().time_since_epoch())
                    .count());
    };
    {
      // Announce ready, and repeat it until Clock{0} comes: the world's reader may match our writer
      // after our writer matched it, and a volatile reader drops what was sent before that.
      vigil_idl::StepDone ready;
      stamp(ready.stamp(), kReady);
      seq = 0;  // the ready announcement is not part of the run
      ready.participant(me), ready.step(kReady);
      // The world may wait for slower members before it sends Clock 0 (its discovery timeout).
      const auto until = std::chrono::steady_clock::now() +
                         std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                             std::chrono::duration<double>(timeout));
      do w_done->write(&ready);
      while (!Wait(in, 0.25, [&] { return in.clocks.count(0) > 0; }) && !g_stop &&
             std::chrono::steady_clock::now() < until);
    }

    // The agent: straight lines at constant speed, fuel burnt in flight and while waiting away from
    // the base and the depots, refuelled at the base, buying fuel at a depot up to the command's
    // fuel_target (0 = a full tank).
    vigil_idl::AgentState s;
    s.agent(id), s.at(mine->start_node()), s.destination(-1), s.needs_command(true);
    s.x(node[mine->start_node()].first), s.y(node[mine->start_node()].second);
    s.fuel(mine->fuel_capacity() > 0 ? mine->initial_fuel() : 0.0);
    const double dt = cfg.step();
    double fuel_target = 0;                    // of the leg being flown
    std::deque<std::pair<int, double>> route;  // legs after it: node, fuel target
    auto refuel = [&](double target) {
      if (mine->fuel_capacity() <= 0) return;
      const double level =
          target > 0 ? std::min(target, mine->fuel_capacity()) : mine->fuel_capacity();
      const double amount = std::max(0.0, level - s.fuel());
      s.fuel(s.fuel() + amount), s.fuel_bought(s.fuel_bought() + amount);
    };
    auto burn = [&](double t) {
      if (mine->fuel_capacity() <= 0) return;
      s.fuel(s.fuel() - t * mine->consumption_rate());
      s.fuel_used(s.fuel_used() + t * mine->consumption_rate());
    };
    bool lost_world = false;
    for (std::uint64_t k = 0;; ++k) {
      vigil_idl::Clock clock;
      if (!Wait(in, 60, [&] { return in.clocks.count(k) > 0; })) {
        if (g_stop) break;
        std::fprintf(stderr, "%s: no Clock for step %llu within 60 s (did the world stop?)\n",
                     me.c_str(), static_cast<unsigned long long>(k));
        lost_world = true;
        break;
      }
      std::vector<vigil_idl::AgentCommand> cmds;
      {
        std::lock_guard<std::mutex> lock(in.mu);
        clock = in.clocks[k];
      }
      if (k > 0 && !clock.free_running()) {
        if (decentralized) {
          Wait(in, 30, [&] { return in.decider->Complete(k - 1, clock); });
        } else {
          const auto want = clock.expected().size() > kAgentCommandTopic
                                ? clock.expected()[kAgentCommandTopic]
                                : 0u;
          Wait(in, 30, [&] { return in.commands[k - 1].size() >= want; });
        }
      }
      {
        std::lock_guard<std::mutex> lock(in.mu);
        cmds = in.commands[k - (k > 0)];
        if (k > 0) in.commands.erase(k - 1);
        in.clocks.erase(k);
      }
      std::uint32_t published[kTopics] = {0};
      if (decentralized && !clock.final()) {
        std::vector<vigil::sim::Payload> outs;
        {
          std::lock_guard<std::mutex> lock(in.mu);
          outs = in.decider->Step(clock);
        }
        for (auto& p : outs) {
          vigil::sim::Envelope e;
          vigil_idl::Stamp st;
          stamp(st, k);
          vigil::ddsbus::StampFromIdl(st, &e);
          e.payload = std::move(p);
          if (const auto* a = std::get_if<vigil::sim::AgentState>(&e.payload)) {
            auto d = vigil::ddsbus::ToIdl(e, *a);
            w_state->write(&d);
            ++published[kAgentStateTopic];
            std::lock_guard<std::mutex> lock(in.mu);
            in.decider->Add(e);  // we read our own state next step, as the teammates do
          } else if (const auto* q = std::get_if<vigil::sim::SensorQuery>(&e.payload)) {
            auto d = vigil::ddsbus::ToIdl(e, *q);
            w_query->write(&d);
            ++published[kSensorQueryTopic];
          }
        }
      } else if (!clock.final()) {
        bool reached = false;
        if (k > 0) {                            // move from (k-1)dt to k dt
          const double t0 = clock.time() - dt;  // as vigil's agent: the Clock's time less a step
          if (s.destination() < 0 || s.out_of_fuel()) {
            if (s.at() != 0 && s.at() < kDepotNodes && !s.out_of_fuel()) burn(dt);
          } else {
            const auto [tx, ty] = node[s.destination()];
            const double dx = tx - s.x(), dy = ty - s.y();
            const double rem = std::sqrt(dx * dx + dy * dy);  // not hypot: the same bits as vigil
            const double fly = std::min(dt, rem / mine->speed());
            s.at(-1);
            s.distance(s.distance() + fly * mine->speed());
            burn(fly);
            if (fly * mine->speed() < rem) {
              // The fraction first, as vigil's agent computes it, so both give the same bits.
              const double f = fly * mine->speed() / rem;
              s.x(s.x() + (tx - s.x()) * f), s.y(s.y() + (ty - s.y()) * f);
            } else {
              s.x(tx), s.y(ty), s.at(s.destination()), s.destination(-1), s.arrival_time(t0 + fly);
              if (s.at() == 0 || s.at() > kDepotNodes) {
                refuel(s.at() == 0 ? 0.0 : fuel_target);
                s.refuels(s.refuels() + 1);
              } else {
                burn(dt - fly);
                reached = true;
              }
            }
          }
        }
        for (const auto& c : cmds)
          if (c.agent() == id) {
            s.destination(c.destination()), fuel_target = c.fuel_target();
            route.clear();
            for (const auto& w : c.then()) route.emplace_back(w.node(), w.fuel_target());
            const auto now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                 std::chrono::system_clock::now().time_since_epoch())
                                 .count();
            s.command_latency_ns(now - c.sent_wall_ns());
          }
        // On a node of a route: depart for the next leg in this step (the state shows the visit).
        while (s.destination() < 0 && s.at() >= 0 && !route.empty()) {
          s.destination(route.front().first), fuel_target = route.front().second;
          route.pop_front();
          if (s.destination() == s.at()) s.destination(-1);
        }
        if (s.destination() == s.at()) s.destination(-1);
        s.needs_command(s.at() >= 0 && s.destination() < 0);
        if (reached) {
          vigil_idl::SensorQuery q;
          stamp(q.stamp(), k);
          q.agent(id), q.stationary(static_cast<unsigned>(s.at())), q.time(s.arrival_time());
          w_query->write(&q);
          ++published[kSensorQueryTopic];
        }
        stamp(s.stamp(), k);
        w_state->write(&s);
        ++published[kAgentStateTopic];
      }
      vigil_idl::StepDone done;
      stamp(done.stamp(), k);
      ++published[kStepDoneTopic];
      done.participant(me), done.step(k),
          done.published(std::vector<std::uint32_t>(published, published + kTopics));
      w_done->write(&done);
      if (clock.final()) break;
    }
    w_done->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0));
    (void)r_config;
    return g_stop ? 130 : lost_world ? 1 : 0;
  };
  const int rc = run();
  // Teardown, bounded: Fast DDS 2.9.1 can deadlock deleting a secure participant while peers go
  // away at the same moment (SecurityManager::remove_participant against remove_writer); then
  // exit without it: the set already has everything this agent sent.
  std::promise<void> gone;
  auto left = gone.get_future();
  std::thread([&] {
    part->delete_contained_entities();
    factory->delete_participant(part);
    gone.set_value();
  }).detach();
  if (left.wait_for(std::chrono::seconds(5)) != std::future_status::ready) {
    std::fprintf(stderr, "%s: the participant did not leave within 5 s; exiting without it\n",
                 me.c_str());
    std::fflush(stderr);
    std::_Exit(rc);
  }
  return rc;
}
