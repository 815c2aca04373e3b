#include "sim/components/world.h"

#include <algorithm>

#include "sim/lockstep.h"

namespace vigil::sim {

WorldComponent::WorldComponent(const MissionSpec& spec, const Mission& mission)
    : spec_(spec),
      mission_(mission),
      truth_(mission.MakeGroundTruth(spec)),
      last_present_(spec.stationary.size(), 0.0),
      missed_(spec.stationary.size(), false) {
  for (const auto& m : spec.mobile) last_arrival_[m.id] = {m.start_node, 0.0};
}

void WorldComponent::Membership(const StepContext& ctx, Outbox& out) const {
  auto event = [&](EventKind kind, const std::string& name, const std::string& text) {
    const auto id = AgentIdOf(name);
    out.Publish(MissionEvent{kind, id ? *id : 0, kNoNode, ctx.time, 0.0, 0.0, text});
  };
  for (const auto& n : ctx.dropped) {
    event(EventKind::kParticipantLost, n, n);
    if (n == "planner" && spec_.runtime.variant == Variant::kCentral)
      event(EventKind::kVariantChanged, n,
            mission_.SupportsDecentralized()
                ? "decentralized: planner lost, the agents decide for themselves"
                : "none: planner lost and the " + mission_.Name() +
                      " mission has no decentralized variant; the agents hold");
  }
  for (const auto& n : ctx.joined) event(EventKind::kParticipantJoined, n, n);
}

void WorldComponent::Step(const StepContext& ctx, std::span<const Envelope> inbox, Outbox& out) {
  if (ctx.final) return;
  Membership(ctx, out);
  double obs_time = 0.0;
  for (const auto& e : inbox) {
    const auto* s = std::get_if<AgentState>(&e.payload);
    if (s == nullptr) continue;
    obs_time = e.time;
    auto& last = last_arrival_[s->agent];
    const bool arrived =
        s->at != kNoNode && (s->at != last.first || s->arrival_time != last.second);
    if (s->at != kNoNode) last = {s->at, s->arrival_time};
    if (arrived && s->at == kBaseNode) {
      out.Publish(MissionEvent{EventKind::kRefuel, s->agent, kBaseNode, s->arrival_time,
                               static_cast<double>(s->refuels), 0.0, ""});
    }
    double& bought = bought_[s->agent];
    if (const DepotSpec* d = spec_.DepotAt(s->at); d != nullptr && arrived) {
      // The agent bought fuel_bought - bought on arrival: the world prices it (§3.2, 3.34).
      const double amount = std::max(0.0, s->fuel_bought - bought);
      out.Publish(MissionEvent{EventKind::kPurchase, s->agent, s->at, s->arrival_time, amount,
                               amount * d->price, d->name});
    }
    bought = s->fuel_bought;
    const int i = s->at > 0 ? spec_.StationaryIndex(static_cast<std::uint32_t>(s->at)) : -1;
    if (i >= 0) {
      const auto u = static_cast<std::size_t>(i);
      if (arrived) {
        const double gap = s->arrival_time - last_present_[u];
        out.Publish(MissionEvent{EventKind::kVisit, s->agent, s->at, s->arrival_time, gap,
                                 spec_.stationary[u].deadline - gap, ""});
        missed_[u] = false;
      }
      last_present_[u] = e.time;
    }
    if (s->out_of_fuel && !dry_[s->agent]) {
      dry_[s->agent] = true;
      out.Publish(MissionEvent{EventKind::kOutOfFuel, s->agent, kNoNode, e.time, 0.0, 0.0,
                               "out of fuel (the tank ran dry; the agent stops where it is)"});
    }
  }
  WorldState w;
  w.time = ctx.step == 0 ? 0.0 : ctx.time - ctx.dt;
  if (ctx.step > 0 && obs_time > 0) w.time = obs_time;
  for (std::size_t i = 0; i < spec_.stationary.size(); ++i) {
    const double r = spec_.stationary[i].deadline;
    const double slack = r - (w.time - last_present_[i]);
    w.slack.push_back(slack);
    if (slack < 0 && !missed_[i]) {
      missed_[i] = true;
      out.Publish(MissionEvent{EventKind::kDeadlineMissed, 0,
                               static_cast<std::int32_t>(spec_.stationary[i].id),
                               last_present_[i] + r, 0.0, slack, "revisit deadline missed"});
    }
  }
  if (truth_) truth_->Step(ctx, inbox, w, out);
  out.Publish(std::move(w));
}

}  // namespace vigil::sim
