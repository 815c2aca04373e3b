// vigil's external mobile agent on Eclipse Cyclone DDS (C API; types from idl/dds/vigil.idl by
// Cyclone's idlc): it stands in for "agent/ID" in a central run, flies where the planner sends it
// and keeps the lock-step of docs/protocol.md (protocol 5). Nothing of vigil and nothing of Fast
// DDS is used: what it needs of the wire is in docs/protocol.md, "Other DDS implementations".
//   usage: vigil_cyclone_agent --id ID [--domain N] [--timeout SECONDS]
// --timeout (default 60): how long to wait for the MissionConfig, for the endpoints to match and
// for each Clock. Cyclone is configured by the XML in CYCLONEDDS_URI; when that is unset the agent
// sets it to kLoopback below (UDP on 127.0.0.1 only, unicast discovery).
#include <dds/dds.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "vigil.h"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void Stop(int) { g_stop = 1; }

// 5 added the join handshake on vigil/Control, which external participants are not asked to answer.
constexpr std::uint32_t kProtocol = 7;
constexpr std::int32_t kDepotNodes = 1000000;  // a priced depot is node 1000000 + its id
constexpr std::uint64_t kReadyStep = ~std::uint64_t{0};
constexpr int kTopicCount = 9;  // Clock=0, StepDone=1, AgentState=2, AgentCommand=3, SensorQuery=4
constexpr int kDone = 1, kState = 2, kCommand = 3, kQuery = 4;

// Cyclone must reach vigil's Fast DDS participants where they listen: UDP on loopback (their
// shared memory is Fast DDS's own), unicast discovery to the RTPS ports of participant indices
// 0..64 on 127.0.0.1 (vigil.xml's maxInitialPeersRange is 64), no multicast.
const char kLoopback[] =
    "<CycloneDDS><Domain id=\"any\"><General>"
    "<Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
    "<AllowMulticast>false</AllowMulticast></General>"
    "<Discovery><ParticipantIndex>auto</ParticipantIndex>"
    "<MaxAutoParticipantIndex>64</MaxAutoParticipantIndex>"
    "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>"
    "</Domain></CycloneDDS>";

std::int64_t NowNs() { return dds_time(); }

struct Tick {
  bool last = false, free_running = false;
  std::vector<std::uint32_t> expected;
};
struct Order {
  std::uint32_t agent;
  std::int32_t destination;
  std::int64_t sent_wall_ns;
  double fuel_target;  // at a depot: buy up to this level (0 = a full tank)
  std::vector<std::pair<std::int32_t, double>> then;  // the route after it: node, fuel target
};

// What the agent knows of its run, copied out of the MissionConfig.
struct Run {
  bool known = false;
  std::uint32_t protocol = 0;
  std::string variant;
  double dt = 0;
  bool found_me = false;
  vigil_idl_MobileConfig me{};
  std::map<std::int32_t, std::pair<double, double>> where;  // node id -> position (0 = base)
  int sensor_processes = 0;
};

// Everything received so far.
struct Inbox {
  Run run;
  std::map<std::uint64_t, Tick> ticks;                 // Clock by step
  std::map<std::uint64_t, std::vector<Order>> orders;  // AgentCommand by stamp step
};

// Takes every sample `reader` holds, handing each valid one to `use`.
template <typename T>
void Drain(dds_entity_t reader, const std::function<void(const T&)>& use) {
  constexpr int kBatch = 16;
  for (;;) {
    void* loan[kBatch] = {nullptr};
    dds_sample_info_t info[kBatch];
    const dds_return_t n = dds_take(reader, loan, info, kBatch, kBatch);
    if (n <= 0) return;
    for (int i = 0; i < n; ++i)
      if (info[i].valid_data) use(*static_cast<const T*>(loan[i]));
    dds_return_loan(reader, loan, n);
    if (n < kBatch) return;
  }
}

struct Qos {
  dds_qos_t* q = dds_create_qos();
  Qos() = default;
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;
  ~Qos() { dds_delete_qos(q); }
};

// vigil.xml's profiles, in Cyclone's words, with plain CDR stated (what Fast DDS 2.9 speaks).
void Reliable(Qos& qos, dds_durability_kind_t durability, dds_history_kind_t history, int depth) {
  dds_qset_reliability(qos.q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos.q, durability);
  dds_qset_history(qos.q, history, depth);
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(qos.q, 1, &xcdr1);
}

const char* PolicyName(std::uint32_t id) {
  switch (id) {
    case DDS_DURABILITY_QOS_POLICY_ID:
      return "durability";
    case DDS_PARTITION_QOS_POLICY_ID:
      return "partition";
    case DDS_RELIABILITY_QOS_POLICY_ID:
      return "reliability";
    case DDS_HISTORY_QOS_POLICY_ID:
      return "history";
    case DDS_LIVELINESS_QOS_POLICY_ID:
      return "liveliness";
    case DDS_DEADLINE_QOS_POLICY_ID:
      return "deadline";
    case DDS_OWNERSHIP_QOS_POLICY_ID:
      return "ownership";
    case DDS_DATA_REPRESENTATION_QOS_POLICY_ID:
      return "data representation";
    case DDS_TYPE_CONSISTENCY_ENFORCEMENT_QOS_POLICY_ID:
      return "type consistency";
    default:
      return "another policy";
  }
}

// An endpoint we wait for: how many remote ends it has matched, and the last QoS policy that
// kept a remote end from matching (0: none).
struct Endpoint {
  const char* what;
  dds_entity_t e;
  bool writer;
  int need;
  int Matched() const {
    if (writer) {
      dds_publication_matched_status_t s{};
      dds_get_publication_matched_status(e, &s);
      return static_cast<int>(s.current_count);
    }
    dds_subscription_matched_status_t s{};
    dds_get_subscription_matched_status(e, &s);
    return static_cast<int>(s.current_count);
  }
  std::uint32_t Refused() const {
    if (writer) {
      dds_offered_incompatible_qos_status_t s{};
      dds_get_offered_incompatible_qos_status(e, &s);
      return s.total_count ? s.last_policy_id : 0;
    }
    dds_requested_incompatible_qos_status_t s{};
    dds_get_requested_incompatible_qos_status(e, &s);
    return s.total_count ? s.last_policy_id : 0;
  }
};

class Agent {
 public:
  Agent(unsigned id, int domain, double timeout)
      : id_(id), domain_(domain), timeout_(timeout), name_("agent/" + std::to_string(id)) {}
  ~Agent() {
    if (participant_ > 0) dds_delete(participant_);
  }
  Agent(const Agent&) = delete;
  Agent& operator=(const Agent&) = delete;

  int Main() {
    if (!Join()) return 1;
    if (!Pump(timeout_, [&] { return in_.run.known; })) {
      std::fprintf(stderr,
                   "%s: no MissionConfig on domain %d within %g s (is the world running?)\n",
                   name_.c_str(), domain_, timeout_);
      return 1;
    }
    const Run& run = in_.run;
    if (run.protocol != kProtocol || run.variant != "central" || !run.found_me) {
      std::fprintf(stderr,
                   "%s: the run (protocol %u, variant %s) is not a protocol-%u central run with "
                   "mobile agent %u\n",
                   name_.c_str(), run.protocol, run.variant.c_str(), kProtocol, id_);
      return 2;
    }
    if (!Endpoints()) return 1;
    if (!AnnounceReady()) return g_stop ? 130 : 1;
    return Fly();
  }

 private:
  bool Join() {
    Qos qos;
    dds_qset_entity_name(qos.q, name_.c_str());
    participant_ = dds_create_participant(domain_, qos.q, nullptr);
    if (participant_ < 0) {
      std::fprintf(stderr, "%s: cannot create a participant on domain %d: %s (CYCLONEDDS_URI?)\n",
                   name_.c_str(), domain_, dds_strretcode(participant_));
      return false;
    }
    Qos pub, sub;
    const char* mine = name_.c_str();
    dds_qset_partition(pub.q, 1, &mine);  // protocol 3: we speak in our own name's partition
    dds_qset_partition1(sub.q, "*");      // and hear every partition
    publisher_ = dds_create_publisher(participant_, pub.q, nullptr);
    subscriber_ = dds_create_subscriber(participant_, sub.q, nullptr);
    waitset_ = dds_create_waitset(participant_);
    Qos config;
    Reliable(config, DDS_DURABILITY_TRANSIENT_LOCAL, DDS_HISTORY_KEEP_LAST, 1);
    config_ = Reader(&vigil_idl_MissionConfig_desc, "vigil/MissionConfig", config);
    return publisher_ > 0 && subscriber_ > 0 && waitset_ > 0 && config_ > 0;
  }

  dds_entity_t Reader(const dds_topic_descriptor_t* type, const char* topic, const Qos& qos) {
    const dds_entity_t t = dds_create_topic(participant_, type, topic, nullptr, nullptr);
    if (t < 0) return t;
    const dds_entity_t r = dds_create_reader(subscriber_, t, qos.q, nullptr);
    if (r > 0) dds_waitset_attach(waitset_, dds_create_readcondition(r, DDS_ANY_STATE), r);
    return r;
  }
  dds_entity_t Writer(const dds_topic_descriptor_t* type, const char* topic) {
    Qos qos;  // vigil_writer
    Reliable(qos, DDS_DURABILITY_TRANSIENT_LOCAL, DDS_HISTORY_KEEP_LAST, 200);
    const dds_entity_t t = dds_create_topic(participant_, type, topic, nullptr, nullptr);
    return t < 0 ? t : dds_create_writer(publisher_, t, qos.q, nullptr);
  }

  // Waits up to `seconds` for `ready`, taking whatever arrives meanwhile.
  bool Pump(double seconds, const std::function<bool()>& ready) {
    const dds_time_t until = NowNs() + static_cast<dds_time_t>(seconds * 1e9);
    for (;;) {
      Take();
      if (ready()) return true;
      if (g_stop || NowNs() > until) return false;
      dds_waitset_wait(waitset_, nullptr, 0, DDS_MSECS(50));
    }
  }

  void Take() {
    Drain<vigil_idl_MissionConfig>(config_, [&](const vigil_idl_MissionConfig& c) {
      Run& run = in_.run;
      if (run.known) return;  // the first one (the oldest run's) is ours
      run.known = true;
      run.protocol = c.protocol_version;
      run.variant = c.variant;
      run.dt = c.step;
      run.where[0] = {c.base_x, c.base_y};
      for (std::uint32_t i = 0; i < c.stationary._length; ++i) {
        const auto& n = c.stationary._buffer[i];
        run.where[static_cast<std::int32_t>(n.id)] = {n.x, n.y};
      }
      for (std::uint32_t i = 0; i < c.depots._length; ++i) {
        const auto& d = c.depots._buffer[i];
        run.where[kDepotNodes + static_cast<std::int32_t>(d.id)] = {d.x, d.y};
      }
      for (std::uint32_t i = 0; i < c.mobile._length; ++i)
        if (c.mobile._buffer[i].id == id_) run.me = c.mobile._buffer[i], run.found_me = true;
      for (std::uint32_t i = 0; i < c.participants._length; ++i)
        run.sensor_processes += std::strncmp(c.participants._buffer[i], "sensor/", 7) == 0;
    });
    if (clock_ > 0)
      Drain<vigil_idl_Clock>(clock_, [&](const vigil_idl_Clock& c) {
        Tick& t = in_.ticks[c.step];
        t.last = c.final, t.free_running = c.free_running;
        t.expected.assign(c.expected._buffer, c.expected._buffer + c.expected._length);
      });
    if (command_ > 0)
      Drain<vigil_idl_AgentCommand>(command_, [&](const vigil_idl_AgentCommand& c) {
        {
          Order o{c.agent, c.destination, c.sent_wall_ns, c.fuel_target, {}};
          for (std::uint32_t i = 0; i < c.then._length; ++i)
            o.then.emplace_back(c.then._buffer[i].node, c.then._buffer[i].fuel_target);
          in_.orders[c.stamp.step].push_back(std::move(o));
        }
      });
  }

  bool Endpoints() {
    Qos qos;  // vigil_reader
    Reliable(qos, DDS_DURABILITY_VOLATILE, DDS_HISTORY_KEEP_ALL, 0);
    clock_ = Reader(&vigil_idl_Clock_desc, "vigil/Clock", qos);
    command_ = Reader(&vigil_idl_AgentCommand_desc, "vigil/AgentCommand", qos);
    state_ = Writer(&vigil_idl_AgentState_desc, "vigil/AgentState");
    query_ = Writer(&vigil_idl_SensorQuery_desc, "vigil/SensorQuery");
    done_ = Writer(&vigil_idl_StepDone_desc, "vigil/StepDone");
    if (clock_ < 0 || command_ < 0 || state_ < 0 || query_ < 0 || done_ < 0) {
      std::fprintf(stderr, "%s: cannot create the endpoints\n", name_.c_str());
      return false;
    }
    for (dds_entity_t e : {clock_, command_})
      dds_set_status_mask(e, DDS_DATA_AVAILABLE_STATUS | DDS_SUBSCRIPTION_MATCHED_STATUS |
                                 DDS_REQUESTED_INCOMPATIBLE_QOS_STATUS);
    for (dds_entity_t e : {state_, query_, done_})
      dds_set_status_mask(e, DDS_PUBLICATION_MATCHED_STATUS | DDS_OFFERED_INCOMPATIBLE_QOS_STATUS);
    // Readers of AgentState: world, planner, logger; of SensorQuery: the sensors and the logger; of
    // StepDone: the world (protocol 7). Writers of Clock: the world; of AgentCommand: the planner.
    const std::vector<Endpoint> ends = {
        {"AgentState readers", state_, true, 3},
        {"SensorQuery readers", query_, true, in_.run.sensor_processes + 1},
        {"StepDone readers", done_, true, 1},
        {"Clock writers", clock_, false, 1},
        {"AgentCommand writers", command_, false, 1}};
    const auto all = [&] {
      for (const auto& e : ends)
        if (e.Matched() < e.need) return false;
      return true;
    };
    if (Pump(timeout_, all)) return true;
    std::string why;
    for (const auto& e : ends) {
      const int have = e.Matched();
      const std::uint32_t refused = e.Refused();
      if (have >= e.need && !refused) continue;
      why += std::string(why.empty() ? "" : ", ") + e.what + " " + std::to_string(have) + "/" +
             std::to_string(e.need);
      if (refused) why += std::string(" (incompatible QoS: ") + PolicyName(refused) + ")";
    }
    std::fprintf(stderr, "%s: endpoints did not match within %g s (matched/needed: %s)\n",
                 name_.c_str(), timeout_, why.c_str());
    return false;
  }

  void Stamp(vigil_idl_Stamp& s, std::uint64_t step) {
    s.step = step;
    s.time = static_cast<double>(step) * in_.run.dt;
    s.source = const_cast<char*>(name_.c_str());
    s.seq = seq_++;
    s.wall_ns = NowNs();
  }

  void WriteDone(std::uint64_t step, std::uint32_t (&published)[kTopicCount]) {
    vigil_idl_StepDone d{};
    Stamp(d.stamp, step);
    d.participant = const_cast<char*>(name_.c_str());
    d.step = step;
    d.published._buffer = published;
    d.published._length = d.published._maximum = kTopicCount;
    dds_write(done_, &d);
  }

  // "Ready" (step 2^64-1, seq 0, not counted in the run's sequence), again every 0.25 s until
  // Clock 0: a volatile reader that matched us after a write did not get it.
  bool AnnounceReady() {
    std::uint32_t none[kTopicCount] = {0};
    const dds_time_t until = NowNs() + static_cast<dds_time_t>(timeout_ * 1e9);
    while (!g_stop && NowNs() < until) {
      WriteDone(kReadyStep, none);
      seq_ = 0;
      if (Pump(0.25, [&] { return in_.ticks.count(0) > 0; })) return true;
    }
    std::fprintf(stderr, "%s: announced ready, but no Clock 0 came within %g s\n", name_.c_str(),
                 timeout_);
    return false;
  }

  // Takes on fuel up to `target` (0 = a full tank), never beyond capacity.
  void Refuel(vigil_idl_AgentState& s, double target) const {
    const vigil_idl_MobileConfig& m = in_.run.me;
    if (m.fuel_capacity <= 0) return;
    const double level = target > 0 ? std::min(target, m.fuel_capacity) : m.fuel_capacity;
    const double amount = std::max(0.0, level - s.fuel);
    s.fuel += amount, s.fuel_bought += amount;
  }

  // Fuel for `seconds` of flight, or of waiting away from the base and the depots; a tank that runs
  // dry stays at 0 and the agent is out of fuel (it stops where it is).
  void Burn(vigil_idl_AgentState& s, double seconds) const {
    const vigil_idl_MobileConfig& m = in_.run.me;
    if (m.fuel_capacity <= 0) return;
    const double f = seconds * m.consumption_rate;
    if (f > s.fuel) {
      s.fuel_used += s.fuel, s.fuel = 0, s.out_of_fuel = true, s.destination = -1;
      return;
    }
    s.fuel -= f, s.fuel_used += f;
  }

  // Moves from t0 to t0 + dt: a straight line at constant speed, refuelled at the base and at
  // the depots (up to the command's fuel_target). Returns
  // whether a stationary agent was reached. The arithmetic is the one the in-process agent does,
  // operation for operation, so that the recording is the same to the last bit
  // (docs/protocol.md, "Other DDS implementations").
  bool Move(vigil_idl_AgentState& s, double t0) {
    const vigil_idl_MobileConfig& m = in_.run.me;
    const double dt = in_.run.dt;
    if (s.out_of_fuel) return false;
    if (s.destination < 0) {
      if (s.at != 0 && s.at < kDepotNodes) Burn(s, dt);  // on the ground at the base and depots
      return false;
    }
    const auto [gx, gy] = in_.run.where.at(s.destination);
    const double dx = gx - s.x, dy = gy - s.y;
    const double left = std::sqrt(dx * dx + dy * dy);
    double flown = std::min(dt, left / m.speed);
    if (m.fuel_capacity > 0 && m.consumption_rate > 0 && s.fuel < flown * m.consumption_rate) {
      flown = std::max(0.0, s.fuel / m.consumption_rate);
      s.out_of_fuel = true;
    }
    const double share = left > 0 ? flown * m.speed / left : 0.0;
    const double nx = s.x + dx * share, ny = s.y + dy * share;
    s.at = -1;
    s.distance += flown * m.speed;
    Burn(s, flown);
    if (s.out_of_fuel || flown * m.speed < left) {
      if (s.out_of_fuel) s.fuel = 0, s.destination = -1;
      s.x = nx, s.y = ny;
      return false;
    }
    s.x = gx, s.y = gy, s.at = s.destination, s.destination = -1;
    s.arrival_time = t0 + flown;
    if (s.at == 0 || s.at > kDepotNodes) {
      Refuel(s, s.at == 0 ? 0.0 : fuel_target_);
      ++s.refuels;
      return false;
    }
    Burn(s, dt - flown);  // waits at the stationary agent for the rest of the step
    return true;
  }

  int Fly() {
    const vigil_idl_MobileConfig& m = in_.run.me;
    vigil_idl_AgentState s{};
    s.agent = id_;
    s.at = m.start_node;
    s.destination = -1;
    s.x = in_.run.where[m.start_node].first, s.y = in_.run.where[m.start_node].second;
    s.fuel = m.fuel_capacity > 0 ? m.initial_fuel : 0.0;
    for (std::uint64_t k = 0;; ++k) {
      if (!Pump(timeout_, [&] { return in_.ticks.count(k) > 0; })) {
        if (g_stop) return 130;
        std::fprintf(stderr, "%s: no Clock %llu within %g s (did the world stop?)\n", name_.c_str(),
                     static_cast<unsigned long long>(k), timeout_);
        return 1;
      }
      const Tick tick = in_.ticks[k];
      in_.ticks.erase(k);
      std::vector<Order> orders;
      if (k > 0) {  // the planner's commands of step k-1 (all of them, for every agent)
        const std::uint32_t want =
            tick.free_running || tick.expected.size() <= kCommand ? 0 : tick.expected[kCommand];
        Pump(timeout_, [&] { return in_.orders[k - 1].size() >= want; });
        orders = std::move(in_.orders[k - 1]);
        in_.orders.erase(k - 1);
      }
      std::uint32_t published[kTopicCount] = {0};
      if (!tick.last) {
        const double now = static_cast<double>(k) * in_.run.dt;
        const bool reached = k > 0 && Move(s, now - in_.run.dt);
        for (const Order& o : orders) {
          // A command naming no node is refused (it stays in the recording, the metrics count it).
          if (o.agent != id_ || s.out_of_fuel || !in_.run.where.count(o.destination)) continue;
          bool known = true;
          for (const auto& w : o.then) known = known && in_.run.where.count(w.first) > 0;
          if (!known) continue;
          s.destination = o.destination, fuel_target_ = o.fuel_target;
          route_.assign(o.then.begin(), o.then.end());
          if (o.sent_wall_ns > 0) s.command_latency_ns = NowNs() - o.sent_wall_ns;
        }
        // On a node of a route: depart for the next leg in this step (the state shows the visit).
        while (s.destination < 0 && s.at >= 0 && !route_.empty() && !s.out_of_fuel) {
          s.destination = route_.front().first, fuel_target_ = route_.front().second;
          route_.pop_front();
          if (s.destination == s.at) s.destination = -1;
        }
        if (s.destination == s.at && s.at >= 0) s.destination = -1;  // already there
        s.needs_command = s.at >= 0 && s.destination < 0 && !s.out_of_fuel;
        if (reached) {
          vigil_idl_SensorQuery q{};
          Stamp(q.stamp, k);
          q.agent = id_, q.stationary = static_cast<std::uint32_t>(s.at), q.time = s.arrival_time;
          dds_write(query_, &q);
          ++published[kQuery];
        }
        Stamp(s.stamp, k);
        dds_write(state_, &s);
        ++published[kState];
      }
      ++published[kDone];  // the StepDone counts itself, and goes last
      WriteDone(k, published);
      if (tick.last) break;
    }
    dds_wait_for_acks(done_, DDS_SECS(5));
    return 0;
  }

  const unsigned id_;
  const int domain_;
  const double timeout_;
  double fuel_target_ = 0.0;                           // of the leg being flown
  std::deque<std::pair<std::int32_t, double>> route_;  // the legs after it
  const std::string name_;
  dds_entity_t participant_ = 0, publisher_ = 0, subscriber_ = 0, waitset_ = 0;
  dds_entity_t config_ = 0, clock_ = 0, command_ = 0, state_ = 0, query_ = 0, done_ = 0;
  std::uint64_t seq_ = 0;
  Inbox in_;
};

}  // namespace

int main(int argc, char** argv) {
  unsigned id = 0;
  int domain = 17;
  double timeout = 60;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string opt = argv[i];
    if (opt == "--id")
      id = static_cast<unsigned>(std::atoi(argv[i + 1]));
    else if (opt == "--domain")
      domain = std::atoi(argv[i + 1]);
    else if (opt == "--timeout")
      timeout = std::atof(argv[i + 1]);
  }
  if (id == 0 || domain < 0 || domain > 232 || !(timeout > 0)) {
    std::fprintf(stderr,
                 "usage: vigil_cyclone_agent --id ID [--domain 0..232] [--timeout SECONDS > 0]\n");
    return 2;
  }
  setenv("CYCLONEDDS_URI", kLoopback, 0);  // an explicit CYCLONEDDS_URI wins
  std::signal(SIGINT, Stop);
  std::signal(SIGTERM, Stop);
  return Agent(id, domain, timeout).Main();
}
