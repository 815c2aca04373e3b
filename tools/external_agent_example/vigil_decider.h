#pragma once
/// \file
/// The external agent's decentralized variant. There the agents decide for themselves, and two
/// of them never claim the same stationary agent only because every one runs the same
/// Coordinator on the same knowledge (sim/coordinator.h). An agent of your own that joins such a
/// set must decide exactly as its teammates do, so this example does not re-implement the
/// decision: it runs vigil's own agent (sim::AgentComponent: kinematics, fuel, and the mission's
/// Coordinator replica) on the samples it reads, converted with vigil's IDL conversion. The
/// central variant needs none of this (external_agent.cc flies the planner's commands itself).

#include <algorithm>
#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "services/dds/dds_process.h"
#include "services/dds/idl_convert.h"
#include "sim/components/agent.h"
#include "sim/mission.h"
#include "vigil.h"

namespace external {

namespace vs = vigil::sim;

class VigilDecider {
 public:
  /// The run's MissionSpec from the world's MissionConfig, and agent `id` of it.
  VigilDecider(const vigil_idl::MissionConfig& config, std::uint32_t id)
      : spec_(vigil::ddsbus::SpecOfConfig(vigil::ddsbus::ConfigFromIdl(config))),
        mission_(MissionOf(spec_)),
        agent_(std::make_unique<vs::AgentComponent>(spec_, *mission_, id)) {}

  /// The lock-step topics this agent reads (besides Clock): AgentState, and what the mission's
  /// Coordinator learns from (SensorReport and MissionEvent in pursuit).
  std::vector<vs::Topic> Reads() const { return agent_->Subscriptions(); }

  /// A sample read from the set (or this agent's own, looped back).
  void Add(vs::Envelope e) { by_step_[e.step].push_back(std::move(e)); }

  /// The samples of `step` that `next` (the Clock of step + 1) announces on the topics we read
  /// are all in.
  bool Complete(std::uint64_t step, const vigil_idl::Clock& next) const {
    std::vector<std::uint32_t> have(vs::kTopicCount, 0);
    if (const auto it = by_step_.find(step); it != by_step_.end())
      for (const auto& e : it->second) ++have[static_cast<std::size_t>(e.topic())];
    for (const vs::Topic t : Reads()) {
      const auto i = static_cast<std::size_t>(t);
      if (i < next.expected().size() && have[i] < next.expected()[i]) return false;
    }
    return true;
  }

  /// One step at `clock`: consumes the samples of the step before (in consumption order) and
  /// returns what this agent publishes, unstamped. Its own AgentState, once stamped and sent,
  /// goes back in with Add (the agent reads it the next step, as its teammates do).
  std::vector<vs::Payload> Step(const vigil_idl::Clock& clock) {
    const vs::Clock c = std::get<vs::Clock>(vigil::ddsbus::FromIdl(clock).payload);
    std::vector<vs::Envelope> inbox;
    if (c.step > 0) {
      inbox = std::move(by_step_[c.step - 1]);
      std::stable_sort(inbox.begin(), inbox.end(), vs::ConsumeOrder);
    }
    while (!by_step_.empty() && by_step_.begin()->first < c.step) by_step_.erase(by_step_.begin());
    vs::StepContext ctx{c.step, c.time, spec_.runtime.step, c.final, c.end_reason};
    ctx.dropped = c.dropped;
    ctx.joined = c.joined;
    ctx.resume = c.resume;
    vs::Outbox out;
    agent_->Step(ctx, inbox, out);
    return std::move(out.items());
  }

 private:
  static const vs::Mission* MissionOf(const vs::MissionSpec& spec) {
    const vs::Mission* m = vs::FindMission(spec.runtime.mission);
    if (m == nullptr) throw std::invalid_argument("unknown mission '" + spec.runtime.mission + "'");
    return m;
  }
  vs::MissionSpec spec_;
  const vs::Mission* mission_;
  std::unique_ptr<vs::AgentComponent> agent_;
  std::map<std::uint64_t, std::vector<vs::Envelope>> by_step_;
};

}  // namespace external
