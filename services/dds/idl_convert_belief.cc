#include "services/dds/idl_convert.h"

namespace vigil::ddsbus {

vigil_idl::PursuitBelief ToIdl(const sim::Envelope& e, const sim::PursuitBelief& m) {
  vigil_idl::PursuitBelief d;
  StampToIdl(e, &d.stamp());
  d.detection_node(m.detection_node);
  d.detection_time(m.detection_time);
  d.paths_time(m.paths_time);
  d.origin_node(m.origin_node);
  d.origin_time(m.origin_time);
  d.path_count(m.path_count);
  d.truncated(m.truncated);
  for (const auto& p : m.paths) {
    vigil_idl::BeliefPath q;
    q.nodes(p.nodes);
    q.probability(p.probability);
    d.paths().push_back(std::move(q));
  }
  d.node_mass(m.node_mass);
  return d;
}

sim::Envelope FromIdl(const vigil_idl::PursuitBelief& d) {
  sim::Envelope e;
  StampFromIdl(d.stamp(), &e);
  sim::PursuitBelief b;
  b.detection_node = d.detection_node();
  b.detection_time = d.detection_time();
  b.paths_time = d.paths_time();
  b.origin_node = d.origin_node();
  b.origin_time = d.origin_time();
  b.path_count = d.path_count();
  b.truncated = d.truncated();
  for (const auto& q : d.paths()) b.paths.push_back({q.nodes(), q.probability()});
  b.node_mass = d.node_mass();
  e.payload = std::move(b);
  return e;
}

}  // namespace vigil::ddsbus
