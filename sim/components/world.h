#pragma once
/// \file
/// The world's ground truth: from the agents' states it keeps the slack time of every stationary
/// agent (3.41: reset to r_i while an agent is at it, decreasing at rate 1 otherwise), reports
/// visits, refuels, fuel purchases at priced depots (with their price) and missed deadlines, and
/// runs the mission's extra ground truth.

#include <map>
#include <memory>

#include "sim/component.h"
#include "sim/mission.h"

namespace vigil::sim {

class WorldComponent : public Component {
 public:
  WorldComponent(const MissionSpec& spec, const Mission& mission);
  std::vector<Topic> Subscriptions() const override { return {Topic::kAgentState}; }
  std::vector<Topic> Publications() const override {
    return {Topic::kWorldState, Topic::kMissionEvent};
  }
  void Step(const StepContext& ctx, std::span<const Envelope> inbox, Outbox& out) override;

 private:
  /// MissionEvents of the step's membership changes (losses, joins, the planner's failover).
  void Membership(const StepContext& ctx, Outbox& out) const;

  const MissionSpec& spec_;
  const Mission& mission_;
  std::unique_ptr<GroundTruth> truth_;
  std::vector<double> last_present_;
  std::vector<bool> missed_;
  std::map<std::uint32_t, std::pair<std::int32_t, double>> last_arrival_;
  std::map<std::uint32_t, bool> dry_;
  std::map<std::uint32_t, double> bought_;  ///< AgentState::fuel_bought last seen, per agent
};

}  // namespace vigil::sim
