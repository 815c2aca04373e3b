#include "services/dds/idl_convert.h"

namespace vigil::ddsbus {

vigil_idl::WorldState ToIdl(const sim::Envelope& e, const sim::WorldState& m) {
  vigil_idl::WorldState d;
  StampToIdl(e, &d.stamp());
  d.time(m.time);
  d.slack(m.slack);
  d.truth(m.truth);
  return d;
}

vigil_idl::MissionEvent ToIdl(const sim::Envelope& e, const sim::MissionEvent& m) {
  vigil_idl::MissionEvent d;
  StampToIdl(e, &d.stamp());
  d.kind(static_cast<std::uint32_t>(m.kind));
  d.agent(m.agent);
  d.node(m.node);
  d.time(m.time);
  d.value(m.value);
  d.slack(m.slack);
  d.text(m.text);
  return d;
}

sim::Envelope FromIdl(const vigil_idl::WorldState& d) {
  sim::Envelope e;
  StampFromIdl(d.stamp(), &e);
  e.payload = sim::WorldState{d.time(), d.slack(), d.truth()};
  return e;
}

sim::Envelope FromIdl(const vigil_idl::MissionEvent& d) {
  sim::Envelope e;
  StampFromIdl(d.stamp(), &e);
  e.payload = sim::MissionEvent{static_cast<sim::EventKind>(d.kind()),
                                d.agent(),
                                d.node(),
                                d.time(),
                                d.value(),
                                d.slack(),
                                d.text()};
  return e;
}

vigil_idl::MissionConfig ConfigToIdl(const RunConfig& c, const sim::MissionSpec& spec) {
  vigil_idl::MissionConfig d;
  d.protocol_version(kProtocolVersion);
  d.run_id(c.run_id);
  d.scenario_json(c.scenario_json);
  d.variant(c.variant);
  d.mission(c.mission);
  d.step(spec.runtime.step);
  d.steps(spec.Steps());
  d.participants(c.participants);
  d.has_base(spec.has_base);
  d.base_x(spec.base.x());
  d.base_y(spec.base.y());
  for (const auto& s : spec.stationary) {
    vigil_idl::NodeConfig n;
    n.id(s.id), n.x(s.position.x()), n.y(s.position.y()), n.deadline(s.deadline);
    d.stationary().push_back(n);
  }
  for (const auto& m : spec.mobile) {
    vigil_idl::MobileConfig n;
    n.id(m.id), n.speed(m.speed), n.fuel_capacity(m.fuel_capacity);
    n.consumption_rate(m.consumption_rate), n.initial_fuel(m.initial_fuel),
        n.start_node(m.start_node);
    d.mobile().push_back(n);
  }
  for (const auto& k : spec.depots) {
    vigil_idl::DepotConfig n;
    n.id(k.id), n.x(k.position.x()), n.y(k.position.y()), n.price(k.price);
    d.depots().push_back(n);
  }
  return d;
}

RunConfig ConfigFromIdl(const vigil_idl::MissionConfig& d) {
  RunConfig c;
  c.protocol_version = d.protocol_version();
  c.run_id = d.run_id();
  c.scenario_json = d.scenario_json();
  c.variant = d.variant();
  c.mission = d.mission();
  c.mission_time = static_cast<double>(d.steps()) * d.step();
  c.participants = d.participants();
  return c;
}

vigil_idl::Control ControlToIdl(const ControlNote& c) {
  vigil_idl::Control d;
  d.run_id(c.run_id);
  d.participant(c.participant);
  d.event(c.event);
  d.detail(c.detail);
  d.wall_ns(c.wall_ns != 0 ? c.wall_ns : sim::WallNanos());
  return d;
}

ControlNote ControlFromIdl(const vigil_idl::Control& d) {
  return {d.run_id(), d.participant(), d.event(), d.detail(), "", d.wall_ns()};
}

}  // namespace vigil::ddsbus
