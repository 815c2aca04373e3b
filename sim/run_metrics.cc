#include "sim/run_metrics.h"

#include <algorithm>

#include "sim/sensing/sensing_mission.h"

namespace vigil::sim {

double RunMetrics::CaptureIndex() const {
  if (intruders == 0) return 0.0;
  return (static_cast<double>(captured) - static_cast<double>(lost)) / intruders;
}

double RunMetrics::PeriodicCostRate() const {
  if (purchases.empty()) return 0.0;
  const Purchase& last = purchases.back();
  std::vector<double> at;  // times of that agent's purchases at that depot
  for (const auto& p : purchases)
    if (p.agent == last.agent && p.node == last.node) at.push_back(p.time);
  if (at.size() < 3 || !(last.time > at[1])) return 0.0;
  double cost = 0.0;
  for (const auto& p : purchases)
    if (p.time > at[1] && p.time <= last.time) cost += p.cost;
  return cost / (last.time - at[1]);
}

bool RunMetrics::AllVisited() const {
  return std::all_of(stationary.begin(), stationary.end(),
                     [](const StationaryMetrics& s) { return s.visits > 0; });
}

MetricsAccumulator::MetricsAccumulator(const MissionSpec& spec)
    : spec_(spec),
      sensing_(spec.ConfigAs<SensingConfig>()),
      idle_sum_(spec.stationary.size(), 0.0),
      idle_n_(spec.stationary.size(), 0) {
  for (const auto& s : spec.stationary) {
    StationaryMetrics sm;
    sm.id = s.id;
    sm.worst_slack = s.deadline;
    m_.stationary.push_back(sm);
  }
  m_.worst_slack = m_.stationary.empty() ? 0.0 : m_.stationary.front().worst_slack;
  for (const auto& s : m_.stationary) m_.worst_slack = std::min(m_.worst_slack, s.worst_slack);
  for (const auto& a : spec.mobile) agents_[a.id].id = a.id;
}

void MetricsAccumulator::Add(const Envelope& e) {
  ++m_.samples;
  if (const auto* c = std::get_if<Clock>(&e.payload)) {
    m_.steps = std::max<std::uint64_t>(m_.steps, c->step + 1);
  } else if (const auto* w = std::get_if<WorldState>(&e.payload)) {
    m_.mission_time = std::max(m_.mission_time, w->time);
    if (sensing_ != nullptr)
      for (std::size_t i = 0; i + kEpochFields <= w->truth.size(); i += kEpochFields)
        epoch_node_[static_cast<std::uint64_t>(w->truth[i])] =
            static_cast<std::uint32_t>(w->truth[i + 1]);
    for (std::size_t i = 0; i < w->slack.size() && i < m_.stationary.size(); ++i) {
      const double idle = spec_.stationary[i].deadline - w->slack[i];
      idle_sum_[i] += idle;
      ++idle_n_[i];
      m_.stationary[i].idle_max = std::max(m_.stationary[i].idle_max, idle);
      m_.stationary[i].worst_slack = std::min(m_.stationary[i].worst_slack, w->slack[i]);
    }
  } else if (const auto* ev = std::get_if<MissionEvent>(&e.payload)) {
    const int i = ev->node > 0 ? spec_.StationaryIndex(static_cast<std::uint32_t>(ev->node)) : -1;
    if (ev->kind == EventKind::kVisit && i >= 0) {
      auto& s = m_.stationary[static_cast<std::size_t>(i)];
      ++s.visits;
      s.idle_max = std::max(s.idle_max, ev->value);
      s.worst_slack = std::min(s.worst_slack, ev->slack);
    } else if (ev->kind == EventKind::kDeadlineMissed && i >= 0) {
      ++m_.stationary[static_cast<std::size_t>(i)].missed;
      ++m_.missed_deadlines;
    } else if (ev->kind == EventKind::kPurchase) {
      m_.purchases.push_back({ev->time, ev->agent, ev->node, ev->value, ev->slack});
      m_.fuel_cost += ev->slack;
      agents_[ev->agent].fuel_cost += ev->slack;
    } else if (ev->kind == EventKind::kMission) {
      if (ev->text == kIntruderEnter) ++m_.intruders;
      if (ev->text == kIntruderCaptured) ++m_.captured;
      if (ev->text == kIntruderLost) ++m_.lost;
      if (ev->text == kInformationReached)
        m_.pair_reached = true, m_.pair_final_time = ev->time, m_.pair_cost = ev->value;
    }
  } else if (const auto* r = std::get_if<SensorReport>(&e.payload); r && sensing_ != nullptr) {
    const SensingSite* site = SiteOf(*sensing_, r->stationary);
    if (site == nullptr) return;
    const SiteClassifier k = ClassifierOf(*sensing_, *site);
    const std::size_t width = kReadingHead + site->variances.size();
    for (std::size_t i = 0; i + width <= r->detections.size(); i += width) {
      const std::span<const double> z(r->detections.data() + i + kReadingHead,
                                      site->variances.size());
      collected_[r->stationary].push_back({static_cast<std::uint64_t>(r->detections[i]),
                                           r->detections[i + 1], r->query_time,
                                           Fuse(*sensing_, *site, z) >= k.threshold});
    }
  } else if (const auto* cmd = std::get_if<AgentCommand>(&e.payload)) {
    bool ok = spec_.IsNode(cmd->destination);
    for (const auto& leg : cmd->then) ok = ok && spec_.IsNode(leg.node);
    if (!ok) ++m_.refused_commands;
  } else if (const auto* a = std::get_if<AgentState>(&e.payload)) {
    auto& am = agents_[a->agent];
    am.id = a->agent;
    am.fuel_used = a->fuel_used;
    am.fuel_bought = a->fuel_bought;
    am.distance = a->distance;
    am.refuels = a->refuels;
    am.out_of_fuel = a->out_of_fuel;
  }
}

RunMetrics MetricsAccumulator::Result() const {
  RunMetrics r = m_;
  for (std::size_t i = 0; i < r.stationary.size(); ++i) {
    r.stationary[i].idle_mean = idle_n_[i] ? idle_sum_[i] / static_cast<double>(idle_n_[i]) : 0.0;
    r.worst_slack = std::min(r.worst_slack, r.stationary[i].worst_slack);
  }
  for (const auto& [id, a] : agents_) {
    r.agents.push_back(a);
    if (a.out_of_fuel) ++r.out_of_fuel;
  }
  if (sensing_ != nullptr) {
    for (const auto& site : sensing_->sites) {
      SensingMetrics s;
      s.id = site.stationary;
      const SiteClassifier k = ClassifierOf(*sensing_, site);
      s.model_false_alarm = k.false_alarm, s.model_miss = k.miss;
      const auto it = collected_.find(site.stationary);
      std::uint64_t collected = 0;
      if (it != collected_.end()) {
        for (const auto& c : it->second) {
          const auto at = epoch_node_.find(c.epoch);
          if (at == epoch_node_.end()) continue;  // a salvaged recording without that step
          ++collected;
          if (at->second == site.stationary) {
            ++s.present;
            if (c.said_present) {
              ++s.detections;
              s.age_sum += c.query_time - c.time;
            } else {
              ++s.missed;
            }
          } else {
            ++s.absent;
            s.false_alarms += c.said_present;
          }
        }
      }
      s.uncollected = epoch_node_.size() > collected ? epoch_node_.size() - collected : 0;
      r.sensing.push_back(s);
    }
  }
  return r;
}

}  // namespace vigil::sim
