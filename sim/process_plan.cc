#include "sim/process_plan.h"

#include <algorithm>
#include <stdexcept>

#include "sim/components/agent.h"
#include "sim/components/planner.h"
#include "sim/components/sensor.h"
#include "sim/components/world.h"

namespace vigil::sim {

const char* RoleName(Role r) {
  switch (r) {
    case Role::kWorld:
      return "world";
    case Role::kSensor:
      return "sensor";
    case Role::kAgent:
      return "agent";
    case Role::kPlanner:
      return "planner";
    case Role::kLogger:
      return "logger";
  }
  return "?";
}

std::string ParticipantName(Role role, const std::vector<std::uint32_t>& ids) {
  std::string n = RoleName(role);
  if (!ids.empty()) n += "/" + std::to_string(ids.front());
  if (ids.size() > 1) n += "-" + std::to_string(ids.back());
  return n;
}

std::uint32_t SensorsPerProcess(const MissionSpec& spec) {
  if (spec.runtime.sensors_per_process > 0) return spec.runtime.sensors_per_process;
  const auto n = static_cast<std::uint32_t>(spec.stationary.size());
  return std::max<std::uint32_t>(1, (n + kAutoSensorProcesses - 1) / kAutoSensorProcesses);
}

std::vector<ProcessSpec> PlanProcesses(const MissionSpec& spec) {
  std::vector<ProcessSpec> plan;
  plan.push_back({"world", Role::kWorld, {}});
  const std::size_t per = SensorsPerProcess(spec);
  for (std::size_t i = 0; i < spec.stationary.size(); i += per) {
    ProcessSpec p{"", Role::kSensor, {}};
    for (std::size_t j = i; j < std::min(spec.stationary.size(), i + per); ++j)
      p.ids.push_back(spec.stationary[j].id);
    p.name = ParticipantName(Role::kSensor, p.ids);
    plan.push_back(p);
  }
  for (const auto& m : spec.mobile)
    plan.push_back({ParticipantName(Role::kAgent, {m.id}), Role::kAgent, {m.id}});
  if (spec.runtime.variant == Variant::kCentral) plan.push_back({"planner", Role::kPlanner, {}});
  plan.push_back({"logger", Role::kLogger, {}});
  return plan;
}

std::vector<std::unique_ptr<Component>> MakeComponents(const ProcessSpec& p,
                                                       const MissionSpec& spec, RecordSink* sink) {
  const Mission* mission = FindMission(spec.runtime.mission);
  if (mission == nullptr)
    throw std::invalid_argument("unknown mission '" + spec.runtime.mission + "'");
  std::vector<std::unique_ptr<Component>> c;
  switch (p.role) {
    case Role::kWorld:
      c.push_back(std::make_unique<WorldComponent>(spec, *mission));
      break;
    case Role::kSensor:
      for (auto id : p.ids) c.push_back(std::make_unique<SensorComponent>(spec, *mission, id));
      break;
    case Role::kAgent:
      if (auto own = mission->MakeAgent(spec, p.ids.at(0)))
        c.push_back(std::move(own));
      else
        c.push_back(std::make_unique<AgentComponent>(spec, *mission, p.ids.at(0)));
      break;
    case Role::kPlanner:
      c.push_back(std::make_unique<PlannerComponent>(spec, *mission));
      break;
    case Role::kLogger:
      c.push_back(std::make_unique<LoggerComponent>(sink));
      break;
  }
  return c;
}

ProcessHost::ProcessHost(std::string name, bool is_world,
                         std::vector<std::unique_ptr<Component>> components)
    : name_(std::move(name)), is_world_(is_world), components_(std::move(components)) {
  for (const auto& c : components_) {
    std::vector<bool> s(kTopicCount, false);
    for (Topic t : c->Subscriptions()) s[static_cast<int>(t)] = sub_[static_cast<int>(t)] = true;
    component_sub_.push_back(std::move(s));
  }
}

std::vector<Topic> ProcessHost::Subscriptions() const {
  std::vector<Topic> v;
  for (int t = 0; t < kTopicCount; ++t)
    if (sub_[t]) v.push_back(static_cast<Topic>(t));
  return v;
}

std::vector<Topic> ProcessHost::Publications() const {
  std::vector<bool> pub(kTopicCount, false);
  pub[static_cast<int>(is_world_ ? Topic::kClock : Topic::kStepDone)] = true;
  for (const auto& c : components_)
    for (Topic t : c->Publications()) pub[static_cast<int>(t)] = true;
  std::vector<Topic> v;
  for (int t = 0; t < kTopicCount; ++t)
    if (pub[t]) v.push_back(static_cast<Topic>(t));
  return v;
}

Envelope ProcessHost::Stamp(const StepContext& ctx, Payload p) {
  Envelope e;
  e.step = ctx.step;
  e.time = ctx.time;
  e.source = name_;
  e.seq = seq_++;
  e.wall_ns = WallNanos();
  e.payload = std::move(p);
  ++counts_[static_cast<int>(e.topic())];
  return e;
}

Envelope ProcessHost::StampClock(const Clock& clock) {
  counts_ = {};
  StepContext ctx;
  ctx.step = clock.step;
  ctx.time = clock.time;
  return Stamp(ctx, clock);
}

std::vector<Envelope> ProcessHost::Step(const StepContext& ctx, std::span<const Envelope> inbox) {
  if (!is_world_) counts_ = {};
  std::vector<Envelope> outputs;
  std::vector<Envelope> mine;
  for (std::size_t c = 0; c < components_.size(); ++c) {
    mine.clear();
    for (const auto& e : inbox)
      if (component_sub_[c][static_cast<int>(e.topic())]) mine.push_back(e);
    Outbox out;
    components_[c]->Step(ctx, mine, out);
    if (ctx.final) continue;
    for (auto& p : out.items()) outputs.push_back(Stamp(ctx, std::move(p)));
  }
  if (!is_world_) {
    StepDone done{name_, ctx.step, counts_};
    ++done.published[static_cast<int>(Topic::kStepDone)];
    outputs.push_back(Stamp(ctx, done));
  }
  return outputs;
}

}  // namespace vigil::sim
