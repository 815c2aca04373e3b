#include "services/dds/endpoints.h"

#include <algorithm>

namespace vigil::ddsbus {

std::string TopicPath(sim::Topic t) { return std::string("vigil/") + sim::TopicName(t); }

Endpoints EndpointsOf(const sim::ProcessSpec& p, const sim::MissionSpec& spec) {
  sim::ProcessHost host(p.name, p.role == sim::Role::kWorld, sim::MakeComponents(p, spec, nullptr));
  Endpoints e{host.Publications(), host.Subscriptions()};
  const sim::Topic extra = p.role == sim::Role::kWorld ? sim::Topic::kStepDone : sim::Topic::kClock;
  if (std::find(e.subs.begin(), e.subs.end(), extra) == e.subs.end()) e.subs.push_back(extra);
  return e;
}

Endpoints ExpectedOf(const sim::ProcessSpec& p, const sim::MissionSpec& spec,
                     const std::vector<std::string>& external) {
  auto e = EndpointsOf(p, spec);
  if (std::find(external.begin(), external.end(), p.name) != external.end())
    std::erase_if(e.subs, [](sim::Topic t) {
      return t != sim::Topic::kClock && t != sim::Topic::kAgentCommand;
    });
  return e;
}

std::map<std::string, Endpoints> ExpectedEndpoints(const std::vector<sim::ProcessSpec>& plan,
                                                   const sim::MissionSpec& spec,
                                                   const std::vector<std::string>& external) {
  std::map<std::string, Endpoints> all;
  for (const auto& p : plan) all[p.name] = ExpectedOf(p, spec, external);
  return all;
}

std::string SourceDisagreement(const sim::Envelope& e) {
  const std::string& src = e.source;
  auto agent_is = [&](std::uint32_t id) {
    return src == sim::ParticipantName(sim::Role::kAgent, {id});
  };
  if (const auto* d = std::get_if<sim::StepDone>(&e.payload); d && d->participant != src)
    return "StepDone of '" + d->participant + "' stamped by '" + src + "'";
  if (const auto* a = std::get_if<sim::AgentState>(&e.payload); a && !agent_is(a->agent))
    return "AgentState of agent " + std::to_string(a->agent) + " stamped by '" + src + "'";
  if (const auto* q = std::get_if<sim::SensorQuery>(&e.payload); q && !agent_is(q->agent))
    return "SensorQuery of agent " + std::to_string(q->agent) + " stamped by '" + src + "'";
  return "";
}

namespace {

std::vector<std::string> Paths(const std::vector<sim::Topic>& topics) {
  std::vector<std::string> out;
  for (const auto t : topics) out.push_back(TopicPath(t));
  return out;
}

}  // namespace

std::vector<security::AccessGrant> AccessGrants(const sim::MissionSpec& spec) {
  std::vector<security::AccessGrant> grants;
  for (const auto& p : sim::PlanProcesses(spec)) {
    const auto e = EndpointsOf(p, spec);
    security::AccessGrant g{p.name, Paths(e.pubs), Paths(e.subs)};
    g.subscribe.push_back(kControlTopic);
    if (p.role == sim::Role::kWorld) {
      g.publish.push_back(kConfigTopic);
      g.publish.push_back(kControlTopic);
      g.subscribe.push_back(kControlReplyTopic);
      g.subscribe.push_back(kConfigTopic);  // to see an older run on the domain
    } else {
      g.publish.push_back(kControlReplyTopic);  // its join answers
      g.publish.push_back(TopicPath(sim::Topic::kStepDone));
      g.subscribe.push_back(kConfigTopic);
    }
    grants.push_back(std::move(g));
  }
  // A launcher of part of a set (--only, without the world) learns the run's id from its config.
  // It reads the world's "awaited" notes (a scheduled restart due now).
  grants.push_back(
      {kLauncher, {kControlTopic}, {TopicPath(sim::Topic::kClock), kConfigTopic, kControlTopic}});
  security::AccessGrant observer{kObserver, {}, {kConfigTopic, kControlTopic}};
  for (int i = 0; i < sim::kTopicCount; ++i)
    observer.subscribe.push_back(TopicPath(static_cast<sim::Topic>(i)));
  grants.push_back(std::move(observer));
  for (auto& g : grants) {
    for (auto* v : {&g.publish, &g.subscribe}) {
      std::sort(v->begin(), v->end());
      v->erase(std::unique(v->begin(), v->end()), v->end());
    }
  }
  return grants;
}

}  // namespace vigil::ddsbus
