#include "services/io/record_codec.h"

namespace vigil::io {

namespace {
template <typename Array, typename Field>
void PutCounts(const Array& a, Field* f) {
  for (auto v : a) f->Add(v);
}
template <typename Field>
sim::TopicCounts GetCounts(const Field& f) {
  sim::TopicCounts c{};
  for (int i = 0; i < f.size() && i < sim::kTopicCount; ++i)
    c[static_cast<std::size_t>(i)] = f.Get(i);
  return c;
}

void AgentToPb(const sim::AgentState& s, pb::AgentStatePb* p) {
  p->set_agent(s.agent), p->set_x(s.x), p->set_y(s.y), p->set_fuel(s.fuel), p->set_at(s.at);
  p->set_destination(s.destination), p->set_arrival_time(s.arrival_time);
  p->set_needs_command(s.needs_command), p->set_out_of_fuel(s.out_of_fuel);
  p->set_refuels(s.refuels), p->set_fuel_used(s.fuel_used), p->set_distance(s.distance);
  p->set_command_latency_ns(s.command_latency_ns);
  p->set_fuel_bought(s.fuel_bought);
}

sim::AgentState AgentFromPb(const pb::AgentStatePb& p) {
  return sim::AgentState{p.agent(),
                         p.x(),
                         p.y(),
                         p.fuel(),
                         p.at(),
                         p.destination(),
                         p.arrival_time(),
                         p.needs_command(),
                         p.out_of_fuel(),
                         p.refuels(),
                         p.fuel_used(),
                         p.distance(),
                         p.command_latency_ns(),
                         p.fuel_bought()};
}

struct ToPb {
  pb::Record* r;
  void operator()(const sim::Clock& c) const {
    auto* p = r->mutable_clock();
    p->set_step(c.step), p->set_time(c.time), p->set_final(c.final),
        p->set_free_running(c.free_running), p->set_end_reason(c.end_reason);
    PutCounts(c.expected, p->mutable_expected());
    for (const auto& n : c.dropped) p->add_dropped(n);
    for (const auto& n : c.joined) p->add_joined(n);
    for (const auto& s : c.resume) AgentToPb(s, p->add_resume());
  }
  void operator()(const sim::StepDone& d) const {
    auto* p = r->mutable_step_done();
    p->set_participant(d.participant), p->set_step(d.step);
    PutCounts(d.published, p->mutable_published());
  }
  void operator()(const sim::AgentState& s) const { AgentToPb(s, r->mutable_agent_state()); }
  void operator()(const sim::AgentCommand& c) const {
    auto* p = r->mutable_agent_command();
    p->set_agent(c.agent), p->set_destination(c.destination), p->set_sent_wall_ns(c.sent_wall_ns);
    p->set_fuel_target(c.fuel_target);
    for (const auto& w : c.then) {
      auto* x = p->add_then();
      x->set_node(w.node), x->set_fuel_target(w.fuel_target);
    }
  }
  void operator()(const sim::SensorQuery& q) const {
    auto* p = r->mutable_sensor_query();
    p->set_agent(q.agent), p->set_stationary(q.stationary), p->set_time(q.time);
  }
  void operator()(const sim::SensorReport& s) const {
    auto* p = r->mutable_sensor_report();
    p->set_stationary(s.stationary), p->set_agent(s.agent), p->set_query_time(s.query_time);
    p->set_visits(s.visits);
    for (double d : s.detections) p->add_detections(d);
  }
  void operator()(const sim::WorldState& w) const {
    auto* p = r->mutable_world_state();
    p->set_time(w.time);
    for (double v : w.slack) p->add_slack(v);
    for (double v : w.truth) p->add_truth(v);
  }
  void operator()(const sim::MissionEvent& m) const {
    auto* p = r->mutable_mission_event();
    p->set_kind(static_cast<std::uint32_t>(m.kind)), p->set_agent(m.agent), p->set_node(m.node);
    p->set_time(m.time), p->set_value(m.value), p->set_slack(m.slack), p->set_text(m.text);
  }
  void operator()(const sim::PursuitBelief& b) const {
    auto* p = r->mutable_pursuit_belief();
    p->set_detection_node(b.detection_node), p->set_detection_time(b.detection_time);
    p->set_paths_time(b.paths_time), p->set_origin_node(b.origin_node);
    p->set_origin_time(b.origin_time), p->set_path_count(b.path_count);
    p->set_truncated(b.truncated);
    for (const auto& path : b.paths) {
      auto* q = p->add_paths();
      for (const std::int32_t n : path.nodes) q->add_nodes(n);
      q->set_probability(path.probability);
    }
    for (const double m : b.node_mass) p->add_node_mass(m);
  }
};
}  // namespace

pb::Record ToRecord(const sim::Envelope& e) {
  pb::Record r;
  r.set_step(e.step), r.set_time(e.time), r.set_source(e.source), r.set_seq(e.seq);
  r.set_wall_ns(e.wall_ns), r.set_topic(static_cast<std::uint32_t>(e.topic()));
  std::visit(ToPb{&r}, e.payload);
  return r;
}

bool FromRecord(const pb::Record& r, sim::Envelope* e) {
  e->step = r.step(), e->time = r.time(), e->source = r.source(), e->seq = r.seq();
  e->wall_ns = r.wall_ns(), e->rx_wall_ns = 0;
  switch (r.payload_case()) {
    case pb::Record::kClock: {
      const auto& p = r.clock();
      sim::Clock c{p.step(),         p.time(),       p.final(),
                   p.free_running(), p.end_reason(), GetCounts(p.expected())};
      c.dropped.assign(p.dropped().begin(), p.dropped().end());
      c.joined.assign(p.joined().begin(), p.joined().end());
      for (const auto& s : p.resume()) c.resume.push_back(AgentFromPb(s));
      e->payload = std::move(c);
      return true;
    }
    case pb::Record::kStepDone: {
      const auto& p = r.step_done();
      e->payload = sim::StepDone{p.participant(), p.step(), GetCounts(p.published())};
      return true;
    }
    case pb::Record::kAgentState: {
      e->payload = AgentFromPb(r.agent_state());
      return true;
    }
    case pb::Record::kAgentCommand: {
      const auto& p = r.agent_command();
      sim::AgentCommand c{p.agent(), p.destination(), p.sent_wall_ns(), p.fuel_target(), {}};
      for (const auto& w : p.then()) c.then.push_back({w.node(), w.fuel_target()});
      e->payload = std::move(c);
      return true;
    }
    case pb::Record::kSensorQuery: {
      const auto& p = r.sensor_query();
      e->payload = sim::SensorQuery{p.agent(), p.stationary(), p.time()};
      return true;
    }
    case pb::Record::kSensorReport: {
      const auto& p = r.sensor_report();
      e->payload = sim::SensorReport{p.stationary(),
                                     p.agent(),
                                     p.query_time(),
                                     p.visits(),
                                     {p.detections().begin(), p.detections().end()}};
      return true;
    }
    case pb::Record::kWorldState: {
      const auto& p = r.world_state();
      e->payload = sim::WorldState{
          p.time(), {p.slack().begin(), p.slack().end()}, {p.truth().begin(), p.truth().end()}};
      return true;
    }
    case pb::Record::kMissionEvent: {
      const auto& p = r.mission_event();
      if (p.kind() > static_cast<std::uint32_t>(sim::kLastEventKind)) return false;
      e->payload = sim::MissionEvent{static_cast<sim::EventKind>(p.kind()),
                                     p.agent(),
                                     p.node(),
                                     p.time(),
                                     p.value(),
                                     p.slack(),
                                     p.text()};
      return true;
    }
    case pb::Record::kPursuitBelief: {
      const auto& p = r.pursuit_belief();
      sim::PursuitBelief b;
      b.detection_node = p.detection_node(), b.detection_time = p.detection_time();
      b.paths_time = p.paths_time(), b.origin_node = p.origin_node();
      b.origin_time = p.origin_time(), b.path_count = p.path_count();
      b.truncated = p.truncated();
      for (const auto& q : p.paths())
        b.paths.push_back({{q.nodes().begin(), q.nodes().end()}, q.probability()});
      b.node_mass.assign(p.node_mass().begin(), p.node_mass().end());
      e->payload = std::move(b);
      return true;
    }
    default:
      return false;
  }
}

pb::Record Deterministic(pb::Record r) {
  r.set_wall_ns(0);
  if (r.has_agent_command()) r.mutable_agent_command()->set_sent_wall_ns(0);
  if (r.has_agent_state()) r.mutable_agent_state()->set_command_latency_ns(0);
  if (r.has_clock())
    for (auto& s : *r.mutable_clock()->mutable_resume()) s.set_command_latency_ns(0);
  return r;
}

}  // namespace vigil::io
