#include "sim/mission.h"

#include "sim/marsupial/marsupial_pair.h"
#include "sim/mixed/mixed_mission.h"
#include "sim/pursuit/pursuit_runtime_mission.h"
#include "sim/sensing/sensing_mission.h"
#include "sim/tours/tours_mission.h"
#include "sim/visitation/visitation_mission.h"

namespace vigil::sim {

std::unique_ptr<GroundTruth> Mission::MakeGroundTruth(const MissionSpec&) const { return nullptr; }
std::unique_ptr<SensorModel> Mission::MakeSensorModel(const MissionSpec&, std::uint32_t) const {
  return nullptr;
}
Validation Mission::Validate(const MissionSpec&) const { return std::nullopt; }
std::unique_ptr<Component> Mission::MakeAgent(const MissionSpec&, std::uint32_t) const {
  return nullptr;
}

namespace {
const std::vector<std::unique_ptr<Mission>>& Missions() {
  static const auto* missions = [] {
    auto* v = new std::vector<std::unique_ptr<Mission>>();
    v->push_back(std::make_unique<VisitationMission>());
    v->push_back(std::make_unique<PursuitRuntimeMission>());
    v->push_back(std::make_unique<ToursMission>());
    v->push_back(std::make_unique<SensingMission>());
    v->push_back(std::make_unique<MarsupialMission>());
    v->push_back(std::make_unique<MixedMission>());
    return v;
  }();
  return *missions;
}
}  // namespace

const Mission* FindMission(const std::string& name) {
  for (const auto& m : Missions())
    if (m->Name() == name) return m.get();
  return nullptr;
}

std::vector<std::string> MissionNames() {
  std::vector<std::string> names;
  for (const auto& m : Missions()) names.push_back(m->Name());
  return names;
}

}  // namespace vigil::sim
