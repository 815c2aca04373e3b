#include "services/convert/mission_configs.h"

#include <memory>

#include "services/convert/fuel_convert.h"
#include "services/convert/pursuit_convert.h"
#include "services/io/input_error.h"
#include "sim/marsupial/marsupial_pair.h"
#include "sim/mixed/mixed_mission.h"
#include "sim/pursuit/pursuit_setup.h"
#include "sim/sensing/sensing_config.h"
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

// sensing: the `sensing` section (sites, object, chain; the roads' lengths from `roads`) and the
// visitation options.
void FillSensing(const pb::Scenario& sc, const std::string& source, sim::SensingConfig* config) {
  ReadHeuristic(sc, config);
  const auto& s = sc.sensing();
  if (s.estimator() == "map") {
    config->estimator = placement::Estimator::kMap;
  } else if (!s.estimator().empty() && s.estimator() != "mle") {
    throw io::InputError(source, "sensing.estimator",
                         "expected \"mle\" or \"map\", got \"" + s.estimator() + "\"");
  }
  config->object_mean = s.object_mean();
  if (s.object_variance() != 0) config->object_variance = s.object_variance();
  if (s.object_speed() != 0) config->object_speed = s.object_speed();
  for (const auto& site : s.sites())
    config->sites.push_back(
        {site.stationary(), {site.variances().begin(), site.variances().end()}, site.prior()});
  for (const auto& e : s.initial()) config->initial.emplace_back(e.node(), e.probability());
  for (int i = 0; i < s.transitions_size(); ++i) {
    const auto& t = s.transitions(i);
    double length = -1;
    for (const auto& r : sc.roads())
      if ((r.from() == t.from() && r.to() == t.to()) ||
          (!r.one_way() && r.from() == t.to() && r.to() == t.from()))
        length = r.length();
    if (length < 0)
      throw io::InputError(
          source, FieldPath("sensing.transitions", static_cast<std::size_t>(i), "to"),
          "expected a node joined to `from` by a road in `roads`, got " + std::to_string(t.to()));
    config->roads.push_back({t.from(), t.to(), length, t.probability()});
  }
}

void ReadSensingConfig(const pb::Scenario& sc, const std::string& source, sim::MissionSpec* spec) {
  auto config = std::make_shared<sim::SensingConfig>();
  FillSensing(sc, source, config.get());
  spec->config = std::move(config);
}

// marsupial: the `marsupial_pair` section, the base as the carrier's start, the agents' speeds.
void FillPair(const pb::Scenario& sc, const sim::MissionSpec& spec_so_far,
              sim::MarsupialPairConfig* config) {
  const sim::MissionSpec* spec = &spec_so_far;
  const auto& m = sc.marsupial_pair();
  config->carrier = m.carrier(), config->passenger = m.passenger();
  auto& p = config->problem;
  p.name = sc.name();
  p.carrier_start =
      m.has_carrier_start() ? Point2(m.carrier_start().x(), m.carrier_start().y()) : spec->base;
  config->start_given = m.has_carrier_start();
  if (const auto* c = spec->Mobile(m.carrier())) p.carrier.speed = c->speed;
  if (const auto* q = spec->Mobile(m.passenger())) p.passenger.speed = q->speed;
  p.carrier.sensor_quality = m.carrier_sensor_quality(),
  p.carrier.signature = m.carrier_signature();
  p.passenger.sensor_quality = m.passenger_sensor_quality();
  p.passenger.signature = m.passenger_signature();
  p.reflectivity = m.reflectivity(), p.sensor_constant = m.sensor_constant();
  p.information = m.information();
  if (m.starts() != 0) config->options.starts = static_cast<int>(m.starts());
  if (m.grid() != 0) config->options.grid = static_cast<int>(m.grid());
  if (m.seed() != 0) config->options.seed = m.seed();
}

void ReadMarsupialConfig(const pb::Scenario& sc, const std::string&, sim::MissionSpec* spec) {
  if (!sc.has_marsupial_pair()) return;  // Validate() names the missing section
  auto config = std::make_shared<sim::MarsupialPairConfig>();
  FillPair(sc, *spec, config.get());
  spec->config = std::move(config);
}

// mixed: the sensing mission's part and the pair's, in one configuration (sim/mixed).
void ReadMixedConfig(const pb::Scenario& sc, const std::string& source, sim::MissionSpec* spec) {
  auto config = std::make_shared<sim::MixedConfig>();
  FillSensing(sc, source, config.get());
  if (sc.has_marsupial_pair()) FillPair(sc, *spec, config.get());
  config->has_pair = sc.has_marsupial_pair();
  spec->config = std::move(config);
}

}  // namespace

const std::vector<MissionConfigEntry>& MissionConfigReaders() {
  static const std::vector<MissionConfigEntry> readers = {
      {"visitation-team", &ReadVisitationConfig},
      {"pursuit", &ReadPursuitConfig},
      {"tours", &ReadToursConfig},
      {"sensing", &ReadSensingConfig},
      {"marsupial", &ReadMarsupialConfig},
      {"mixed", &ReadMixedConfig},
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
