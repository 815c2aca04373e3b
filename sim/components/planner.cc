#include "sim/components/planner.h"

namespace vigil::sim {

PlannerComponent::PlannerComponent(const MissionSpec& spec, const Mission& mission)
    : tracker_(spec), coordinator_(mission.MakeCoordinator(spec)) {}

std::vector<Topic> PlannerComponent::Publications() const {
  std::vector<Topic> v{Topic::kAgentCommand};
  for (const Topic t : coordinator_->Publications()) v.push_back(t);
  return v;
}

void PlannerComponent::Step(const StepContext& ctx, std::span<const Envelope> inbox, Outbox& out) {
  if (ctx.final) return;
  tracker_.Membership(ctx);
  for (const auto& id : tracker_.knowledge().lost) commanded_at_.erase(id);
  tracker_.Absorb(ctx.time, inbox);
  // A command sent in the previous step is not yet in the states we hold: skip those agents.
  // Their claim is the command's destination, which their states do not show yet.
  coordinator_->Observe(tracker_.knowledge());
  Knowledge k = tracker_.knowledge();
  std::vector<std::uint32_t> deciding;
  for (const std::uint32_t id : k.Waiting()) {
    const auto it = commanded_at_.find(id);
    if (it == commanded_at_.end() || it->second.first + 1 < ctx.step) deciding.push_back(id);
  }
  for (const auto& [id, sent] : commanded_at_)
    if (sent.first + 1 == ctx.step && k.agents.count(id)) k.agents[id].destination = sent.second;
  if (!deciding.empty()) {
    for (auto c : coordinator_->Decide(k, deciding)) {
      commanded_at_[c.agent] = {ctx.step, c.destination};
      c.sent_wall_ns = WallNanos();
      out.Publish(c);
    }
  }
  coordinator_->Report(k, out);
}

}  // namespace vigil::sim
