#pragma once
/// \file
/// The decision side of a mission. A Coordinator turns a knowledge snapshot (what agents relayed up
/// to the previous step) into commands for the agents that need one. The central variant runs it in
/// the planner for the whole team; the decentralized variant runs the same object in every agent,
/// on the same snapshot, and each agent keeps only its own command. Because the snapshot and the
/// decision are deterministic, teammates that decide in the same step compute the same joint
/// assignment, so two agents never claim the same stationary agent.

#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <span>
#include <vector>

#include "sim/component.h"
#include "sim/envelope.h"
#include "sim/mission_spec.h"

namespace vigil::sim {

/// What a decider knows: the latest state of every agent and when each stationary agent was last
/// seen with an agent at it.
struct Knowledge {
  const MissionSpec* spec = nullptr;
  double time = 0.0;               ///< decision time (the current step's time)
  std::vector<double> last_visit;  ///< per stationary index: last time an agent was there
  std::map<std::uint32_t, AgentState> agents;  ///< latest state per agent id
  std::vector<SensorReport> reports;           ///< sensor answers relayed in the previous step
  std::vector<MissionEvent> events;            ///< the world's events of the previous step
  std::set<std::uint32_t> lost;  ///< agents lost (dropped by the world): not in `agents`

  /// Slack x_i(time) = r_i - (time - last_visit_i) of stationary index i (3.41).
  double Slack(std::size_t i) const;
  /// Agents whose latest state asks for a command, ascending id.
  std::vector<std::uint32_t> Waiting() const;
};

/// Keeps a Knowledge up to date from the samples of each step.
class KnowledgeTracker {
 public:
  explicit KnowledgeTracker(const MissionSpec& spec);
  /// Absorbs a step's inbox (AgentState, SensorReport, MissionEvent) and sets the decision time.
  void Absorb(double now, std::span<const Envelope> inbox);
  /// Applies a step's membership changes: a dropped agent leaves `agents` (its claim is
  /// released) and goes to `lost`; a joining agent's resume state (the world's last view) is
  /// taken as its latest state. Call before Absorb.
  void Membership(const StepContext& ctx);
  const Knowledge& knowledge() const { return k_; }

 private:
  Knowledge k_;
};

class Coordinator {
 public:
  virtual ~Coordinator() = default;
  /// Called every step with the fresh knowledge, before Decide (which runs only when an agent
  /// waits for a command): a coordinator that learns from reports and events folds them here.
  virtual void Observe(const Knowledge&) {}
  /// Commands for the agents in `deciding` (ascending ids), decided one after the other so that
  /// later ones see earlier ones' claims. An agent may get no command (it waits a step).
  virtual std::vector<AgentCommand> Decide(const Knowledge& k,
                                           const std::vector<std::uint32_t>& deciding) = 0;
  /// Topics Observe learns from besides AgentState (e.g. the pursuit authority's SensorReports and
  /// MissionEvents): an agent that runs a replica of the coordinator reads them too, so that every
  /// replica sees what the planner would. Default: none.
  virtual std::vector<Topic> Learns() const { return {}; }
  /// True when Decide changes the coordinator itself (the pursuit authority's loiters and
  /// planner state), not only its result. Deciding replicas in the agents then stay identical
  /// only if each runs Decide on every step on which any agent waits, whether or not its own
  /// agent does; a coordinator whose Decide depends on the Knowledge alone is asked only by the
  /// agents that wait. Default: false.
  virtual bool DecideChangesState() const { return false; }
  /// Topics the coordinator publishes besides AgentCommand when it runs in the planner (e.g. the
  /// pursuit authority's PursuitBelief). Default: none.
  virtual std::vector<Topic> Publications() const { return {}; }
  /// Called by the planner every step after Decide (whether or not anyone decided): publishes
  /// what the coordinator reports on Publications(). Must be deterministic. Default: nothing.
  virtual void Report(const Knowledge&, Outbox&) {}
};

}  // namespace vigil::sim
