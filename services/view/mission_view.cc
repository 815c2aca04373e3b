#include "services/view/mission_view.h"

#include <cmath>
#include <variant>

#include "sim/pursuit/pursuit_setup.h"

namespace vigil::view {
namespace {

constexpr std::size_t kEventsShown = 60;

nlohmann::json BeliefJson(const sim::PursuitBelief& b) {
  nlohmann::json paths = nlohmann::json::array();
  for (const auto& p : b.paths)
    paths.push_back({{"nodes", p.nodes}, {"probability", p.probability}});
  return {{"detection_node", b.detection_node},
          {"detection_time", b.detection_time},
          {"paths_time", b.paths_time},
          {"origin_node", b.origin_node},
          {"origin_time", b.origin_time},
          {"path_count", b.path_count},
          {"truncated", b.truncated},
          {"paths", paths},
          {"node_mass", b.node_mass}};
}

}  // namespace

MissionView::MissionView(const sim::MissionSpec& spec)
    : spec_(spec),
      metrics_(spec),
      slack_(spec.stationary.size(), 0.0),
      missed_(spec.stationary.size(), 0) {
  for (std::size_t i = 0; i < spec.stationary.size(); ++i) slack_[i] = spec.stationary[i].deadline;
  for (const auto& m : spec.mobile) {
    Agent a;
    const auto p = spec.NodePosition(m.start_node);
    a.state.agent = m.id, a.state.x = p.x(), a.state.y = p.y(), a.state.at = m.start_node;
    a.state.fuel = m.fuel_capacity > 0 ? m.initial_fuel : 0.0;
    agents_[m.id] = a;
  }
}

void MissionView::Add(const sim::Envelope& e) {
  metrics_.Add(e);
  if (e.step >= step_) step_ = e.step, time_ = e.time;
  if (e.wall_ns > wall_ns_) wall_ns_ = e.wall_ns;
  if (const auto* a = std::get_if<sim::AgentState>(&e.payload)) {
    Agent& v = agents_[a->agent];
    const double dx = a->x - v.state.x, dy = a->y - v.state.y;
    if (std::hypot(dx, dy) > 1e-9) {
      v.heading = std::atan2(dy, dx);
    } else if (a->destination != sim::kNoNode) {
      const auto to = spec_.NodePosition(a->destination);
      if (std::hypot(to.x() - a->x, to.y() - a->y) > 1e-9)
        v.heading = std::atan2(to.y() - a->y, to.x() - a->x);
    }
    v.state = *a, v.seen = true;
  } else if (const auto* w = std::get_if<sim::WorldState>(&e.payload)) {
    if (w->slack.size() == slack_.size()) slack_ = w->slack;
    truth_ = w->truth;
    if (w->truth.size() >= 2 && spec_.runtime.mission == "pursuit")
      intruder_ = {{"node", w->truth[w->truth.size() - 2]}, {"time", w->truth.back()}};
  } else if (const auto* b = std::get_if<sim::PursuitBelief>(&e.payload)) {
    if (belief_.is_null() || e.step >= belief_step_)
      belief_ = BeliefJson(*b), belief_step_ = e.step;
  } else if (const auto* m = std::get_if<sim::MissionEvent>(&e.payload)) {
    if (m->kind == sim::EventKind::kMission) {
      if (m->text == sim::kIntruderEnter) intruder_ = {{"node", m->node}, {"time", m->time}};
      if (m->text == sim::kIntruderCaptured || m->text == sim::kIntruderLost) intruder_ = nullptr;
    }
    if (m->kind == sim::EventKind::kDeadlineMissed) {
      const int i = spec_.StationaryIndex(static_cast<std::uint32_t>(std::max(0, m->node)));
      if (i >= 0) ++missed_[static_cast<std::size_t>(i)];
    }
    if (m->kind == sim::EventKind::kParticipantLost) lost_.push_back(m->text);
    events_.push_back({{"n", event_count_++},
                       {"kind", sim::EventKindName(m->kind)},
                       {"time", m->time},
                       {"agent", m->agent},
                       {"node", m->node},
                       {"value", m->value},
                       {"text", m->text}});
    if (events_.size() > kEventsShown) events_.pop_front();
  }
}

nlohmann::json MissionView::Map() const {
  nlohmann::json stationary = nlohmann::json::array(), agents = nlohmann::json::array(),
                 roads = nlohmann::json::array();
  for (const auto& s : spec_.stationary)
    stationary.push_back({{"id", s.id},
                          {"name", s.name},
                          {"x", s.position.x()},
                          {"y", s.position.y()},
                          {"deadline", s.deadline}});
  for (const auto& m : spec_.mobile)
    agents.push_back(
        {{"id", m.id}, {"name", m.name}, {"speed", m.speed}, {"fuel_capacity", m.fuel_capacity}});
  if (const auto* p = dynamic_cast<const sim::PursuitSetup*>(spec_.config.get())) {
    // Road nodes are the problem's stationary agents in order, then the base (scenario id 0).
    const auto& net = p->problem.roads;
    auto id = [&](int node) -> std::int64_t {
      return net.IsBase(node) ? 0 : p->stationary_ids.at(static_cast<std::size_t>(node));
    };
    for (int a = 0; a < net.node_count(); ++a)
      for (const auto& arc : net.Arcs(a))
        if (a < arc.to || net.RoadLength(arc.to, a) < 0) roads.push_back({id(a), id(arc.to)});
  }
  return {{"name", spec_.name},
          {"mission", spec_.runtime.mission},
          {"variant", sim::VariantName(spec_.runtime.variant)},
          {"step", spec_.runtime.step},
          {"steps", spec_.Steps()},
          {"has_base", spec_.has_base},
          {"base", {{"x", spec_.base.x()}, {"y", spec_.base.y()}}},
          {"stationary", stationary},
          {"agents", agents},
          {"roads", roads}};
}

nlohmann::json MissionView::Frame() const {
  nlohmann::json agents = nlohmann::json::array(), stationary = nlohmann::json::array();
  for (const auto& entry : agents_) {
    const std::uint32_t id = entry.first;
    const Agent& a = entry.second;
    const sim::MobileSpec* spec = nullptr;
    for (const auto& m : spec_.mobile)
      if (m.id == id) spec = &m;
    agents.push_back({{"id", id},
                      {"x", a.state.x},
                      {"y", a.state.y},
                      {"heading", a.heading},
                      {"at", a.state.at},
                      {"destination", a.state.destination},
                      {"fuel", a.state.fuel},
                      {"fuel_capacity", spec ? spec->fuel_capacity : 0.0},
                      {"out_of_fuel", a.state.out_of_fuel},
                      {"refuels", a.state.refuels},
                      {"seen", a.seen}});
  }
  for (std::size_t i = 0; i < spec_.stationary.size(); ++i)
    stationary.push_back({{"id", spec_.stationary[i].id},
                          {"slack", slack_[i]},
                          {"deadline", spec_.stationary[i].deadline},
                          {"missed", missed_[i]}});
  const auto m = metrics_.Result();
  std::uint64_t visits = 0;
  for (const auto& s : m.stationary) visits += s.visits;
  return {{"step", step_},
          {"time", time_},
          {"wall_ns", wall_ns_},
          {"agents", agents},
          {"stationary", stationary},
          {"truth", truth_},
          {"intruder", intruder_},
          {"belief", belief_},
          {"events", nlohmann::json(std::vector<nlohmann::json>(events_.begin(), events_.end()))},
          {"lost", lost_},
          {"metrics",
           {{"missed_deadlines", m.missed_deadlines},
            {"worst_slack", m.worst_slack},
            {"visits", visits},
            {"intruders", m.intruders},
            {"captured", m.captured},
            {"escaped", m.lost},
            {"out_of_fuel", m.out_of_fuel}}}};
}

}  // namespace vigil::view
