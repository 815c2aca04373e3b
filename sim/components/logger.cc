#include "sim/components/logger.h"

namespace vigil::sim {

std::vector<Topic> LoggerComponent::Subscriptions() const {
  std::vector<Topic> all;
  for (int t = 0; t < kTopicCount; ++t) all.push_back(static_cast<Topic>(t));
  return all;
}

void LoggerComponent::Step(const StepContext& ctx, std::span<const Envelope> inbox, Outbox&) {
  if (sink_ == nullptr) return;
  for (const auto& e : inbox) sink_->Write(e);
  if (ctx.step > 0) sink_->EndStep(ctx.step - 1);
  if (ctx.final) sink_->Finish(ctx.step, ctx.end_reason);
}

}  // namespace vigil::sim
