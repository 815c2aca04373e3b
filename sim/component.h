#pragma once
/// \file
/// A participant's behaviour, independent of the transport: each step it reads the messages of the
/// previous step (already sorted by source, then sequence, and filtered to its subscriptions) and
/// publishes its outputs. The same objects run in one process (InProcessRunner) and one per DDS
/// process (services/dds).

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "sim/envelope.h"

namespace vigil::sim {

struct StepContext {
  std::uint64_t step = 0;
  double time = 0.0;       ///< simulated time of this step
  double dt = 0.0;         ///< simulated time until the next step
  bool final = false;      ///< the run ends: consume the inbox, publish nothing
  std::string end_reason;  ///< when final: why ("completed", "interrupted", ...)
  /// Membership changes at this step (the Clock's): members lost during the step before (their
  /// samples of it are already out of the inbox), members that join now, and the joining agents'
  /// last states as the world saw them (sim/lockstep.h).
  std::vector<std::string> dropped;
  std::vector<std::string> joined;
  std::vector<AgentState> resume;
};

/// Collects what a component publishes during a step; the host stamps source and sequence.
class Outbox {
 public:
  void Publish(Payload p) { items_.push_back(std::move(p)); }
  std::vector<Payload>& items() { return items_; }

 private:
  std::vector<Payload> items_;
};

class Component {
 public:
  virtual ~Component() = default;
  /// Topics whose samples this component wants in its inbox.
  virtual std::vector<Topic> Subscriptions() const = 0;
  /// Topics it may publish (used to compute the matching a DDS process waits for).
  virtual std::vector<Topic> Publications() const = 0;
  /// One step. `inbox` holds the samples of step ctx.step - 1 on the subscribed topics.
  virtual void Step(const StepContext& ctx, std::span<const Envelope> inbox, Outbox& out) = 0;
};

}  // namespace vigil::sim
