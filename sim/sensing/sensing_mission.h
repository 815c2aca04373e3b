#pragma once
/// \file
/// The sensing mission (Chapter 4 on the runtime, docs/sensing.md): an object roams the placement's
/// graph by its Markov chain (4.1) in the world; each stationary agent measures it every epoch with
/// the variances of the agents the placement put there (sensing_model.h); mobile agents collect
/// the readings on their visits (the visitation heuristic, with the placement's revisit deadlines
/// r = b, 4.56); the planner fuses each site's readings and classifies them against the site's
/// threshold (SensingCoordinator). The run's metrics (sim/run_metrics.h) score the same
/// classification against the world's truth: false alarms, missed detections, detection ages.

#include <map>

#include "sim/sensing/sensing_config.h"
#include "sim/sensing/sensing_model.h"
#include "sim/visitation/visitation_mission.h"

namespace vigil::sim {

/// What the planner knows of a site: its latest fused reading and classification.
struct SiteEstimate {
  std::uint64_t epoch = 0;
  double time = 0.0;
  double fused = 0.0;
  bool present = false;
  std::uint64_t readings = 0;    ///< epochs fused so far
  std::uint64_t detections = 0;  ///< of them classified "present"
};

/// The visitation coordinator's decisions, plus the fusion and classification of every report.
class SensingCoordinator : public VisitationCoordinator {
 public:
  explicit SensingCoordinator(const MissionSpec& spec);
  void Observe(const Knowledge& k) override;
  const std::map<std::uint32_t, SiteEstimate>& estimates() const { return estimates_; }

 private:
  const SensingConfig& config_;
  std::map<std::uint32_t, SiteEstimate> estimates_;
};

class SensingMission : public VisitationMission {
 public:
  std::string Name() const override { return "sensing"; }
  std::unique_ptr<Coordinator> MakeCoordinator(const MissionSpec& spec) const override;
  std::unique_ptr<GroundTruth> MakeGroundTruth(const MissionSpec& spec) const override;
  std::unique_ptr<SensorModel> MakeSensorModel(const MissionSpec& spec,
                                               std::uint32_t stationary) const override;
  /// The heuristic and reserve, and the `sensing` section: one site per stationary agent, the
  /// estimator's parameters, a chain whose every node has a road out.
  Validation Validate(const MissionSpec& spec) const override;
};

/// The site of stationary agent `id`, or nullptr.
const SensingSite* SiteOf(const SensingConfig& c, std::uint32_t id);

}  // namespace vigil::sim
