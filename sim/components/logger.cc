#include "sim/components/logger.h"

namespace vigil::sim {

std::vector<Topic> LoggerComponent::Subscriptions() const {
  // Every topic but StepDone (protocol 7): the StepDones of step k are counted in
  // Clock{k+1}.expected, which the recording holds, and they were a delivery per member and step
  // to this one reader (at 51 processes 50 of the ~60 records a step; docs/runtime.md).
  std::vector<Topic> all;
  for (int t = 0; t < kTopicCount; ++t)
    if (static_cast<Topic>(t) != Topic::kStepDone) all.push_back(static_cast<Topic>(t));
  return all;
}

void LoggerComponent::Step(const StepContext& ctx, std::span<const Envelope> inbox, Outbox&) {
  if (sink_ == nullptr) return;
  for (const auto& e : inbox) sink_->Write(e);
  if (ctx.step > 0) sink_->EndStep(ctx.step - 1);
  if (ctx.final) sink_->Finish(ctx.step, ctx.end_reason);
}

}  // namespace vigil::sim
