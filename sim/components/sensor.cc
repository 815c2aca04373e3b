#include "sim/components/sensor.h"

namespace vigil::sim {

SensorComponent::SensorComponent(const MissionSpec& spec, const Mission& mission,
                                 std::uint32_t stationary_id)
    : id_(stationary_id), model_(mission.MakeSensorModel(spec, stationary_id)) {}

void SensorComponent::Step(const StepContext& ctx, std::span<const Envelope> inbox, Outbox& out) {
  if (ctx.final) return;
  for (const auto& e : inbox) {
    if (const auto* w = std::get_if<WorldState>(&e.payload)) {
      if (model_) {
        const auto d = model_->Observe(*w);
        log_.insert(log_.end(), d.begin(), d.end());
      }
    } else if (const auto* q = std::get_if<SensorQuery>(&e.payload)) {
      if (q->stationary != id_) continue;
      out.Publish(SensorReport{id_, q->agent, q->time, ++visits_, log_});
      log_.clear();
    }
  }
}

}  // namespace vigil::sim
