#pragma once
/// \file
/// A mobile agent: straight lines at constant speed, fuel burnt at f_c in flight and while waiting
/// away from the base and the depots, refuelled to capacity on reaching the base (3.40), buying
/// what its command asks for on reaching a priced depot (§3.2). On reaching a stationary
/// agent it queries it. It executes AgentCommands (central variant) or, in the decentralized
/// variant, runs the mission's Coordinator itself on what its teammates announced. In the central
/// variant it keeps the same knowledge all along (where the mission can decide without a
/// planner), so that when the planner is lost it fails over to deciding for itself at once.

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>

#include "sim/component.h"
#include "sim/mission.h"

namespace vigil::sim {

class AgentComponent : public Component {
 public:
  AgentComponent(const MissionSpec& spec, const Mission& mission, std::uint32_t id);
  std::vector<Topic> Subscriptions() const override;
  std::vector<Topic> Publications() const override;
  void Step(const StepContext& ctx, std::span<const Envelope> inbox, Outbox& out) override;

 private:
  /// Moves from ctx.time - dt to ctx.time; returns true on reaching a stationary agent.
  bool Advance(double t0, double dt);
  /// Burns fuel for `duration`; a tank that runs dry stays at 0 and the agent is out of fuel.
  void Burn(double duration);
  /// Takes on fuel up to `target` (0 = a full tank), never beyond capacity; counts it bought.
  void Refuel(double target);
  /// Takes up command `c` (destination, fuel target, route); false, and nothing changed, when it
  /// names a node that does not exist.
  bool Accept(const AgentCommand& c);

  const MissionSpec& spec_;
  const MobileSpec& me_;
  AgentState s_;
  double fuel_target_ = 0.0;    ///< of the leg being flown (AgentCommand::fuel_target)
  std::deque<Waypoint> route_;  ///< legs still to fly after the destination (AgentCommand::then)
  std::unique_ptr<Coordinator> coordinator_;   // where the mission supports decentralized
  std::unique_ptr<KnowledgeTracker> tracker_;  // idem
  bool deciding_ = false;  ///< decides for itself (decentralized, or after the planner's loss)
};

}  // namespace vigil::sim
