#pragma once
/// \file
/// The logger: subscribes to every topic and hands each step's samples, in consumption order, to a
/// RecordSink (services/io/recording_writer writes them to a .vrec file).

#include <string>

#include "sim/component.h"

namespace vigil::sim {

/// Where recorded samples go. Implementations flush at EndStep so that a killed logger leaves
/// every completed step on disk.
class RecordSink {
 public:
  virtual ~RecordSink() = default;
  virtual void Write(const Envelope& e) = 0;
  virtual void EndStep(std::uint64_t step) = 0;
  /// The run ended (`reason`: "completed", "interrupted", ...) after `steps` steps.
  virtual void Finish(std::uint64_t steps, const std::string& reason) = 0;
};

class LoggerComponent : public Component {
 public:
  explicit LoggerComponent(RecordSink* sink) : sink_(sink) {}
  std::vector<Topic> Subscriptions() const override;
  std::vector<Topic> Publications() const override { return {}; }
  void Step(const StepContext& ctx, std::span<const Envelope> inbox, Outbox& out) override;

 private:
  RecordSink* sink_;
};

}  // namespace vigil::sim
