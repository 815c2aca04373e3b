#pragma once
/// \file
/// The central authority of §3.3.1: it learns from what the agents relay and commands every agent
/// that reached its destination, with the mission's Coordinator.

#include <map>
#include <memory>

#include "sim/component.h"
#include "sim/mission.h"

namespace vigil::sim {

class PlannerComponent : public Component {
 public:
  PlannerComponent(const MissionSpec& spec, const Mission& mission);
  std::vector<Topic> Subscriptions() const override {
    return {Topic::kAgentState, Topic::kSensorReport, Topic::kMissionEvent};
  }
  /// AgentCommand, and what the mission's coordinator reports (Coordinator::Publications).
  std::vector<Topic> Publications() const override;
  void Step(const StepContext& ctx, std::span<const Envelope> inbox, Outbox& out) override;

 private:
  KnowledgeTracker tracker_;
  std::unique_ptr<Coordinator> coordinator_;
  std::map<std::uint32_t, std::pair<std::uint64_t, std::int32_t>>
      commanded_at_;  // last command: step, node
};

}  // namespace vigil::sim
