#include "services/dds/idl_convert.h"

namespace vigil::ddsbus {

vigil_idl::AgentState ToIdl(const sim::Envelope& e, const sim::AgentState& m) {
  vigil_idl::AgentState d = AgentToIdl(m);
  StampToIdl(e, &d.stamp());
  return d;
}

vigil_idl::AgentState AgentToIdl(const sim::AgentState& m) {
  vigil_idl::AgentState d;
  d.agent(m.agent);
  d.x(m.x);
  d.y(m.y);
  d.fuel(m.fuel);
  d.at(m.at);
  d.destination(m.destination);
  d.arrival_time(m.arrival_time);
  d.needs_command(m.needs_command);
  d.out_of_fuel(m.out_of_fuel);
  d.refuels(m.refuels);
  d.fuel_used(m.fuel_used);
  d.distance(m.distance);
  d.command_latency_ns(m.command_latency_ns);
  d.fuel_bought(m.fuel_bought);
  return d;
}

vigil_idl::AgentCommand ToIdl(const sim::Envelope& e, const sim::AgentCommand& m) {
  vigil_idl::AgentCommand d;
  StampToIdl(e, &d.stamp());
  d.agent(m.agent);
  d.destination(m.destination);
  d.sent_wall_ns(m.sent_wall_ns);
  d.fuel_target(m.fuel_target);
  for (const auto& w : m.then) {
    vigil_idl::Waypoint x;
    x.node(w.node), x.fuel_target(w.fuel_target);
    d.then().push_back(x);
  }
  return d;
}

sim::Envelope FromIdl(const vigil_idl::AgentState& d) {
  sim::Envelope e;
  StampFromIdl(d.stamp(), &e);
  e.payload = AgentFromIdl(d);
  return e;
}

sim::AgentState AgentFromIdl(const vigil_idl::AgentState& d) {
  return sim::AgentState{d.agent(),
                         d.x(),
                         d.y(),
                         d.fuel(),
                         d.at(),
                         d.destination(),
                         d.arrival_time(),
                         d.needs_command(),
                         d.out_of_fuel(),
                         d.refuels(),
                         d.fuel_used(),
                         d.distance(),
                         d.command_latency_ns(),
                         d.fuel_bought()};
}

sim::Envelope FromIdl(const vigil_idl::AgentCommand& d) {
  sim::Envelope e;
  StampFromIdl(d.stamp(), &e);
  sim::AgentCommand c{d.agent(), d.destination(), d.sent_wall_ns(), d.fuel_target(), {}};
  for (const auto& w : d.then()) c.then.push_back({w.node(), w.fuel_target()});
  e.payload = std::move(c);
  return e;
}

}  // namespace vigil::ddsbus
