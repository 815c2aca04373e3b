#include "sim/visitation/visitation_mission.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "sim/visitation/next_destination.h"

namespace vigil::sim {

std::vector<RefuelPlace> RefuelPlaces(const MissionSpec& spec) {
  std::vector<RefuelPlace> v;
  if (spec.has_base) v.push_back({kBaseNode, spec.base, 0.0});
  for (const auto& d : spec.depots) v.push_back({DepotNode(d.id), d.position, d.price});
  return v;
}

std::pair<std::int32_t, double> NearestPlace(const std::vector<RefuelPlace>& places,
                                             const Point2& from) {
  std::pair<std::int32_t, double> best{kNoNode, std::numeric_limits<double>::infinity()};
  for (const auto& p : places) {
    const double d = (p.position - from).norm();
    if (d < best.second) best = {p.node, d};
  }
  return best;
}

std::int32_t CheapestReachable(const std::vector<RefuelPlace>& places, const Point2& from,
                               double range) {
  const RefuelPlace* best = nullptr;
  double best_d = 0.0;
  for (const auto& p : places) {
    const double d = (p.position - from).norm();
    if (d > range) continue;
    if (best == nullptr || p.price < best->price || (p.price == best->price && d < best_d))
      best = &p, best_d = d;
  }
  return best != nullptr ? best->node : NearestPlace(places, from).first;
}

const VisitationConfig& VisitationConfig::Of(const MissionSpec& spec) {
  static const VisitationConfig defaults;
  const auto* c = spec.ConfigAs<VisitationConfig>();
  return c != nullptr ? *c : defaults;
}

std::vector<AgentCommand> VisitationCoordinator::Decide(
    const Knowledge& k, const std::vector<std::uint32_t>& deciding) {
  std::vector<AgentCommand> commands;
  // Claims: where teammates fly to, or stay at.
  std::set<std::int32_t> claimed;
  std::set<std::uint32_t> pending(deciding.begin(), deciding.end());
  for (const auto& [id, s] : k.agents) {
    if (pending.count(id)) continue;
    if (s.destination > 0)
      claimed.insert(s.destination);
    else if (s.at > 0)
      claimed.insert(s.at);
  }
  for (const std::uint32_t id : deciding) {
    const auto it = k.agents.find(id);
    const MobileSpec* m = spec_.Mobile(id);
    if (it == k.agents.end() || m == nullptr) continue;
    const AgentState& s = it->second;
    ChoiceState c;
    c.position = Point2(s.x, s.y);
    c.current = s.at > 0 ? spec_.StationaryIndex(static_cast<std::uint32_t>(s.at)) : -1;
    c.speed = m->speed;
    for (std::size_t i = 0; i < spec_.stationary.size(); ++i) {
      c.objects.push_back(spec_.stationary[i].position);
      c.deadlines.push_back(spec_.stationary[i].deadline);
      c.slack.push_back(k.Slack(i));
      c.excluded.push_back(claimed.count(static_cast<std::int32_t>(spec_.stationary[i].id)) > 0);
    }
    const int choice = NextDestination(config_.heuristic, c);
    if (choice < 0) continue;  // every object is claimed: wait here a step
    std::int32_t dest =
        static_cast<std::int32_t>(spec_.stationary[static_cast<std::size_t>(choice)].id);
    const std::vector<RefuelPlace> places = RefuelPlaces(spec_);
    const bool at_place = std::any_of(places.begin(), places.end(),
                                      [&](const RefuelPlace& p) { return p.node == s.at; });
    if (m->fuel_capacity > 0 && !places.empty() && !at_place) {
      // Fuel guard: reach the choice and then the nearest refuelling place with the reserve left
      // (§3.3.1 refuelling; with priced depots, §3.2's). Short of it: refuel first, at the
      // cheapest place the fuel reaches (ties: the nearest).
      const Point2 target = spec_.NodePosition(dest);
      const double fuel_per_distance = m->consumption_rate / m->speed;
      const double need =
          ((target - c.position).norm() + NearestPlace(places, target).second) * fuel_per_distance +
          config_.fuel_reserve;
      if (s.fuel < need) dest = CheapestReachable(places, c.position, s.fuel / fuel_per_distance);
    }
    if (dest > 0) claimed.insert(dest);
    commands.push_back(AgentCommand{id, dest, 0});
  }
  return commands;
}

std::unique_ptr<Coordinator> VisitationMission::MakeCoordinator(const MissionSpec& spec) const {
  return std::make_unique<VisitationCoordinator>(spec);
}

Validation VisitationMission::Validate(const MissionSpec& spec) const {
  const VisitationConfig& c = VisitationConfig::Of(spec);
  if (!std::isfinite(c.fuel_reserve) || c.fuel_reserve < 0)
    return FieldError{"runtime.fuel_reserve", "a number >= 0", PrintNumber(c.fuel_reserve)};
  return ValidateHeuristic(c.heuristic);
}

}  // namespace vigil::sim
