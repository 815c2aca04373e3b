#include "sim/coordinator.h"

#include <algorithm>

#include "sim/lockstep.h"

namespace vigil::sim {

double Knowledge::Slack(std::size_t i) const {
  return spec->stationary[i].deadline - (time - last_visit[i]);
}

std::vector<std::uint32_t> Knowledge::Waiting() const {
  std::vector<std::uint32_t> ids;
  for (const auto& [id, s] : agents)
    if (s.needs_command) ids.push_back(id);
  return ids;
}

KnowledgeTracker::KnowledgeTracker(const MissionSpec& spec) {
  k_.spec = &spec;
  k_.last_visit.assign(spec.stationary.size(), 0.0);
}

void KnowledgeTracker::Membership(const StepContext& ctx) {
  for (const auto& name : ctx.dropped)
    if (const auto id = AgentIdOf(name)) {
      k_.agents.erase(*id);
      k_.lost.insert(*id);
    }
  for (const auto& name : ctx.joined)
    if (const auto id = AgentIdOf(name)) k_.lost.erase(*id);
  for (const auto& s : ctx.resume) k_.agents[s.agent] = s;
}

void KnowledgeTracker::Absorb(double now, std::span<const Envelope> inbox) {
  k_.time = now;
  k_.reports.clear();
  k_.events.clear();
  for (const auto& e : inbox) {
    if (const auto* s = std::get_if<AgentState>(&e.payload)) {
      k_.agents[s->agent] = *s;
      if (s->at > 0) {
        const int i = k_.spec->StationaryIndex(static_cast<std::uint32_t>(s->at));
        if (i >= 0)
          k_.last_visit[static_cast<std::size_t>(i)] =
              std::max(k_.last_visit[static_cast<std::size_t>(i)], e.time);
      }
    } else if (const auto* r = std::get_if<SensorReport>(&e.payload)) {
      k_.reports.push_back(*r);
    } else if (const auto* ev = std::get_if<MissionEvent>(&e.payload)) {
      k_.events.push_back(*ev);
    }
  }
}

}  // namespace vigil::sim
