#pragma once
/// \file
/// A stationary agent: keeps its detection log (from the mission's SensorModel) and answers the
/// query of a mobile agent that reached it with the detections since the previous query.

#include <memory>

#include "sim/component.h"
#include "sim/mission.h"

namespace vigil::sim {

class SensorComponent : public Component {
 public:
  SensorComponent(const MissionSpec& spec, const Mission& mission, std::uint32_t stationary_id);
  /// SensorQuery, and WorldState only where the mission gives the sensor a model that observes
  /// the world (pursuit): a visitation sensor's process then receives one sample fewer per step.
  std::vector<Topic> Subscriptions() const override {
    if (!model_) return {Topic::kSensorQuery};
    return {Topic::kSensorQuery, Topic::kWorldState};
  }
  std::vector<Topic> Publications() const override { return {Topic::kSensorReport}; }
  void Step(const StepContext& ctx, std::span<const Envelope> inbox, Outbox& out) override;

 private:
  std::uint32_t id_;
  std::unique_ptr<SensorModel> model_;
  std::vector<double> log_;
  std::uint32_t visits_ = 0;
};

}  // namespace vigil::sim
