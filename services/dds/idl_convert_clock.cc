#include <algorithm>

#include "services/dds/idl_convert.h"

namespace vigil::ddsbus {

namespace {
std::vector<std::uint32_t> CountsToIdl(const sim::TopicCounts& c) { return {c.begin(), c.end()}; }
sim::TopicCounts CountsFromIdl(const std::vector<std::uint32_t>& v) {
  sim::TopicCounts c{};
  std::copy_n(v.begin(), std::min<std::size_t>(v.size(), c.size()), c.begin());
  return c;
}
}  // namespace

void StampToIdl(const sim::Envelope& e, vigil_idl::Stamp* s) {
  s->step(e.step);
  s->time(e.time);
  s->source(e.source);
  s->seq(e.seq);
  s->wall_ns(e.wall_ns);
}

void StampFromIdl(const vigil_idl::Stamp& s, sim::Envelope* e) {
  e->step = s.step();
  e->time = s.time();
  e->source = s.source();
  e->seq = s.seq();
  e->wall_ns = s.wall_ns();
}

vigil_idl::Clock ToIdl(const sim::Envelope& e, const sim::Clock& m) {
  vigil_idl::Clock d;
  StampToIdl(e, &d.stamp());
  d.step(m.step);
  d.time(m.time);
  d.final(m.final);
  d.free_running(m.free_running);
  d.end_reason(m.end_reason);
  d.expected(CountsToIdl(m.expected));
  d.dropped(m.dropped);
  d.joined(m.joined);
  std::vector<vigil_idl::AgentState> resume;
  for (const auto& s : m.resume) resume.push_back(AgentToIdl(s));
  d.resume(resume);
  return d;
}

vigil_idl::StepDone ToIdl(const sim::Envelope& e, const sim::StepDone& m) {
  vigil_idl::StepDone d;
  StampToIdl(e, &d.stamp());
  d.participant(m.participant);
  d.step(m.step);
  d.published(CountsToIdl(m.published));
  return d;
}

sim::Envelope FromIdl(const vigil_idl::Clock& d) {
  sim::Envelope e;
  StampFromIdl(d.stamp(), &e);
  sim::Clock c{d.step(),         d.time(),       d.final(),
               d.free_running(), d.end_reason(), CountsFromIdl(d.expected())};
  c.dropped = d.dropped();
  c.joined = d.joined();
  for (const auto& s : d.resume()) c.resume.push_back(AgentFromIdl(s));
  e.payload = std::move(c);
  return e;
}

sim::Envelope FromIdl(const vigil_idl::StepDone& d) {
  sim::Envelope e;
  StampFromIdl(d.stamp(), &e);
  e.payload = sim::StepDone{d.participant(), d.step(), CountsFromIdl(d.published())};
  return e;
}

}  // namespace vigil::ddsbus
