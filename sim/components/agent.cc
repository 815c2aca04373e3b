#include "sim/components/agent.h"

#include <algorithm>
#include <stdexcept>

namespace vigil::sim {

namespace {
const MobileSpec& FindMobile(const MissionSpec& spec, std::uint32_t id) {
  const MobileSpec* m = spec.Mobile(id);
  if (m == nullptr) throw std::invalid_argument("no mobile agent with id " + std::to_string(id));
  return *m;
}
}  // namespace

AgentComponent::AgentComponent(const MissionSpec& spec, const Mission& mission, std::uint32_t id)
    : spec_(spec), me_(FindMobile(spec, id)) {
  s_.agent = id;
  const Point2 p = spec.NodePosition(me_.start_node);
  s_.x = p.x(), s_.y = p.y();
  s_.fuel = me_.fuel_capacity > 0 ? me_.initial_fuel : 0.0;
  s_.at = me_.start_node;
  s_.needs_command = true;
  deciding_ = spec.runtime.variant == Variant::kDecentralized;
  if (deciding_ || mission.SupportsDecentralized()) {
    coordinator_ = mission.MakeCoordinator(spec);
    tracker_ = std::make_unique<KnowledgeTracker>(spec);
  }
}

std::vector<Topic> AgentComponent::Subscriptions() const {
  std::vector<Topic> v;
  if (!deciding_) v.push_back(Topic::kAgentCommand);
  if (coordinator_) {
    v.push_back(Topic::kAgentState);
    for (const Topic t : coordinator_->Learns()) v.push_back(t);
  }
  return v;
}

std::vector<Topic> AgentComponent::Publications() const {
  return {Topic::kAgentState, Topic::kSensorQuery};
}

void AgentComponent::Burn(double duration) {
  if (me_.fuel_capacity <= 0) return;
  const double f = duration * me_.consumption_rate;
  if (f > s_.fuel) {
    // Runs dry: the tank never goes below 0 and the agent is out of fuel where it is.
    s_.fuel_used += s_.fuel;
    s_.fuel = 0.0;
    s_.out_of_fuel = true;
    s_.destination = kNoNode;
    return;
  }
  s_.fuel -= f;
  s_.fuel_used += f;
}

void AgentComponent::Refuel(double target) {
  if (me_.fuel_capacity <= 0) return;
  const double level = target > 0 ? std::min(target, me_.fuel_capacity) : me_.fuel_capacity;
  const double amount = std::max(0.0, level - s_.fuel);
  s_.fuel += amount;
  s_.fuel_bought += amount;
}

bool AgentComponent::Accept(const AgentCommand& c) {
  if (!spec_.IsNode(c.destination)) return false;
  for (const auto& w : c.then)
    if (!spec_.IsNode(w.node)) return false;
  s_.destination = c.destination;
  fuel_target_ = c.fuel_target;
  route_.assign(c.then.begin(), c.then.end());
  return true;
}

bool AgentComponent::Advance(double t0, double dt) {
  if (s_.out_of_fuel) return false;
  if (s_.destination == kNoNode) {
    // Waiting away from the base burns fuel (3.40); at a depot, as at the base, the agent is on
    // the ground.
    if (s_.at != kBaseNode && !IsDepotNode(s_.at)) Burn(dt);
    return false;
  }
  const Point2 pos(s_.x, s_.y);
  const Point2 target = spec_.NodePosition(s_.destination);
  const double remaining = (target - pos).norm();
  double fly = std::min(dt, remaining / me_.speed);
  // Runs dry before the end of this leg of the step?
  if (me_.fuel_capacity > 0 && me_.consumption_rate > 0 && s_.fuel < fly * me_.consumption_rate) {
    fly = std::max(0.0, s_.fuel / me_.consumption_rate);
    s_.out_of_fuel = true;
  }
  const Point2 next =
      remaining > 0 ? Point2(pos + (target - pos) * (fly * me_.speed / remaining)) : pos;
  s_.at = kNoNode;
  s_.distance += fly * me_.speed;
  Burn(fly);
  if (s_.out_of_fuel) {
    s_.fuel = 0.0;
    s_.x = next.x(), s_.y = next.y();
    s_.destination = kNoNode;
    return false;
  }
  if (fly * me_.speed < remaining) {
    s_.x = next.x(), s_.y = next.y();
    return false;
  }
  // Arrived within the step.
  s_.x = target.x(), s_.y = target.y();
  s_.at = s_.destination;
  s_.destination = kNoNode;
  s_.arrival_time = t0 + fly;
  if (s_.at == kBaseNode || IsDepotNode(s_.at)) {
    // The base fills the tank; a depot sells what the command asked for (§3.2: no time taken).
    Refuel(s_.at == kBaseNode ? 0.0 : fuel_target_);
    ++s_.refuels;
    return false;
  }
  Burn(dt - fly);
  return true;
}

void AgentComponent::Step(const StepContext& ctx, std::span<const Envelope> inbox, Outbox& out) {
  if (ctx.final) return;
  for (const auto& r : ctx.resume)
    if (r.agent == me_.id) s_ = r;  // a restart takes up where the world last saw this agent
  if (coordinator_ &&
      std::find(ctx.dropped.begin(), ctx.dropped.end(), "planner") != ctx.dropped.end())
    deciding_ = true;  // failover: the same Coordinator, on the same knowledge, from this step
  const bool reached = ctx.step > 0 && Advance(ctx.time - ctx.dt, ctx.dt);
  if (tracker_) {
    tracker_->Membership(ctx);
    tracker_->Absorb(ctx.time, inbox);
    coordinator_->Observe(tracker_->knowledge());
  }
  if (deciding_) {
    // Every replica decides for the whole waiting team, on the same knowledge, and this agent
    // keeps its own command. A replica whose Decide changes its state decides on every step on
    // which anyone waits, so that all replicas make the same calls. (While the planner commands,
    // the replicas only observe: identical among the agents, they start deciding together.)
    const Knowledge& k = tracker_->knowledge();
    const auto mine = k.agents.find(me_.id);
    const bool waiting = mine != k.agents.end() && mine->second.needs_command && s_.needs_command;
    const auto team = k.Waiting();
    if (waiting || (coordinator_->DecideChangesState() && !team.empty()))
      for (const auto& c : coordinator_->Decide(k, team))
        if (waiting && c.agent == me_.id) Accept(c);
  } else {
    for (const auto& e : inbox) {
      const auto* c = std::get_if<AgentCommand>(&e.payload);
      if (c == nullptr || c->agent != me_.id || s_.out_of_fuel) continue;
      // No such node: refused, not flown (the command is in the recording; the run metrics
      // count it as refused).
      if (!Accept(*c)) continue;
      if (c->sent_wall_ns > 0 && e.rx_wall_ns > 0)
        s_.command_latency_ns = e.rx_wall_ns - c->sent_wall_ns;
    }
  }
  // At a node of a route: depart for its next leg now (the state still shows the visit).
  while (s_.destination == kNoNode && s_.at != kNoNode && !route_.empty() && !s_.out_of_fuel) {
    s_.destination = route_.front().node;
    fuel_target_ = route_.front().fuel_target;
    route_.pop_front();
    if (s_.destination == s_.at) s_.destination = kNoNode;  // a leg to where it is: done
  }
  if (s_.destination == s_.at && s_.at != kNoNode) s_.destination = kNoNode;  // already there
  s_.needs_command = s_.at != kNoNode && s_.destination == kNoNode && !s_.out_of_fuel;
  if (reached) out.Publish(SensorQuery{me_.id, static_cast<std::uint32_t>(s_.at), s_.arrival_time});
  out.Publish(s_);
}

}  // namespace vigil::sim
