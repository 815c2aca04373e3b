#include "services/convert/fuel_convert.h"

#include <cmath>

#include "services/convert/sensor_entries.h"
#include "services/io/input_error.h"
#include "services/io/json_message.h"

namespace vigil::convert {

FuelScenario FuelScenarioFromProto(const pb::Scenario& s, const std::string& file) {
  FuelScenario out;
  out.name = s.name();
  auto& p = out.problem;
  const auto sensors = SensorEntries(s);  // road junctions carry no sensor: not visited
  for (const auto& entry : sensors) {
    const auto& o = *entry.agent;
    p.objects.push_back(
        {o.id(), o.name(), Point2(o.position().x(), o.position().y()), o.deadline()});
  }
  for (const auto& d : s.depots()) {
    p.depots.push_back({d.id(), d.name(), Point2(d.position().x(), d.position().y()), d.price()});
  }
  if (s.mobile_size() == 0) {
    throw io::InputError(file, "mobile", "expected one mobile agent (the vehicle), got none");
  }
  if (s.mobile_size() > 1) {
    throw io::InputError(file, "mobile",
                         "expected exactly one mobile agent for the fuel problem, got " +
                             std::to_string(s.mobile_size()));
  }
  const auto& m = s.mobile(0);
  p.vehicle.speed = m.speed();
  p.vehicle.capacity = m.fuel_capacity();
  p.vehicle.consumption_rate = m.consumption_rate();
  p.vehicle.initial_fuel =
      m.initial_fuel() == 0.0 && m.fuel_capacity() > 0.0 ? m.fuel_capacity() : m.initial_fuel();
  const auto& f = s.fuel();
  if (!(f.time_budget() >= 0.0) || !std::isfinite(f.time_budget())) {
    throw io::InputError(file, "fuel.time_budget",
                         "expected seconds >= 0, got " + PrintNumber(f.time_budget()));
  }
  out.time_budget = f.time_budget();
  if (auto e = p.Validate()) throw io::InputError(file, ToFileIndex(*e, sensors));
  out.options = FuelBoundsFromProto(s, file);
  return out;
}

fuel::SearchBounds FuelBoundsFromProto(const pb::Scenario& s, const std::string& file) {
  const auto& f = s.fuel();
  fuel::SearchBounds b;
  b.max_tours = f.max_tours();
  b.max_tour_visits = f.max_tour_visits();
  const std::size_t locations = SensorEntries(s).size() + static_cast<std::size_t>(s.depots_size());
  b.max_cycle_length = f.skip_cyclic_search()     ? 0
                       : f.max_cycle_length() > 0 ? f.max_cycle_length()
                                                  : locations + 2;
  b.lookahead = !f.seed_pruning_only();
  if (auto e = b.Validate()) throw io::InputError(file, *e);
  return b;
}

FuelScenario LoadFuelScenario(const std::string& path) {
  pb::Scenario s;
  io::LoadJsonMessage(path, &s);
  return FuelScenarioFromProto(s, path);
}

}  // namespace vigil::convert
