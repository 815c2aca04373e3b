#include "services/convert/mission_configs.h"

#include <memory>

#include "services/convert/fuel_convert.h"
#include "services/convert/pursuit_convert.h"
#include "sim/pursuit/pursuit_setup.h"
#include "sim/tours/tours_config.h"
#include "sim/visitation/visitation_config.h"

namespace vigil::convert {

namespace {

void ReadHeuristic(const pb::Scenario& sc, sim::VisitationConfig* config) {
  const auto& r = sc.runtime();
  if (!r.heuristic().empty()) config->heuristic = r.heuristic();
  config->fuel_reserve = r.fuel_reserve();
}

// visitation-team: `runtime.heuristic` (absent: edf) and `runtime.fuel_reserve`.
void ReadVisitationConfig(const pb::Scenario& sc, const std::string&, sim::MissionSpec* spec) {
  auto config = std::make_shared<sim::VisitationConfig>();
  ReadHeuristic(sc, config.get());
  spec->config = std::move(config);
}

// tours: those two, `runtime.plan` (absent: online) and the `fuel` section's search bounds
// (read as `vigil tours` reads them).
void ReadToursConfig(const pb::Scenario& sc, const std::string& source, sim::MissionSpec* spec) {
  auto config = std::make_shared<sim::ToursConfig>();
  ReadHeuristic(sc, config.get());
  if (!sc.runtime().plan().empty()) config->plan = sc.runtime().plan();
  config->bounds = FuelBoundsFromProto(sc, source);
  spec->config = std::move(config);
}

// pursuit: the scenario's `pursuit` section (absent: no config, which the mission's Validate()
// reports with the field name).
void ReadPursuitConfig(const pb::Scenario& sc, const std::string& source, sim::MissionSpec* spec) {
  if (!sc.has_pursuit()) return;
  const PursuitScenario ps = PursuitFromScenario(sc, source);
  auto setup = std::make_shared<sim::PursuitSetup>();
  setup->problem = ps.problem;
  setup->config.planner = ps.planner;
  setup->config.seed = sc.seed();
  setup->config.planner_work_limit = ps.planner_work_limit;
  setup->config.planner_seconds = ps.planner_time_limit;
  setup->stationary_ids = ps.stationary_ids;
  if (!sc.runtime().has_mission_time()) spec->runtime.mission_time = ps.problem.mission_time;
  spec->config = std::move(setup);
}

}  // namespace

const std::vector<MissionConfigEntry>& MissionConfigReaders() {
  static const std::vector<MissionConfigEntry> readers = {
      {"visitation-team", &ReadVisitationConfig},
      {"pursuit", &ReadPursuitConfig},
      {"tours", &ReadToursConfig},
  };
  return readers;
}

void ReadMissionConfig(const pb::Scenario& scenario, const std::string& source,
                       sim::MissionSpec* spec) {
  for (const auto& entry : MissionConfigReaders())
    if (spec->runtime.mission == entry.mission && entry.read != nullptr)
      entry.read(scenario, source, spec);
}

}  // namespace vigil::convert
