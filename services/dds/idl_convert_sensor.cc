#include "services/dds/idl_convert.h"

namespace vigil::ddsbus {

vigil_idl::SensorQuery ToIdl(const sim::Envelope& e, const sim::SensorQuery& m) {
  vigil_idl::SensorQuery d;
  StampToIdl(e, &d.stamp());
  d.agent(m.agent);
  d.stationary(m.stationary);
  d.time(m.time);
  return d;
}

vigil_idl::SensorReport ToIdl(const sim::Envelope& e, const sim::SensorReport& m) {
  vigil_idl::SensorReport d;
  StampToIdl(e, &d.stamp());
  d.stationary(m.stationary);
  d.agent(m.agent);
  d.query_time(m.query_time);
  d.visits(m.visits);
  d.detections(m.detections);
  return d;
}

sim::Envelope FromIdl(const vigil_idl::SensorQuery& d) {
  sim::Envelope e;
  StampFromIdl(d.stamp(), &e);
  e.payload = sim::SensorQuery{d.agent(), d.stationary(), d.time()};
  return e;
}

sim::Envelope FromIdl(const vigil_idl::SensorReport& d) {
  sim::Envelope e;
  StampFromIdl(d.stamp(), &e);
  e.payload =
      sim::SensorReport{d.stationary(), d.agent(), d.query_time(), d.visits(), d.detections()};
  return e;
}

}  // namespace vigil::ddsbus
