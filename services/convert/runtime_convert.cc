#include "services/convert/runtime_convert.h"

#include <cmath>
#include <set>

#include "sim/lockstep.h"

#include "services/convert/mission_configs.h"
#include "services/convert/sensor_entries.h"
#include "services/io/input_error.h"
#include "services/io/json_message.h"
#include "sim/mission.h"

namespace vigil::convert {

sim::MissionSpec ToMissionSpec(const pb::Scenario& sc, const std::string& source) {
  sim::MissionSpec s;
  s.name = sc.name();
  s.seed = sc.seed();
  const auto sensors = SensorEntries(sc);  // road junctions carry no sensor: not visited
  for (const auto& entry : sensors) {
    const auto& st = *entry.agent;
    s.stationary.push_back(
        {st.id(), st.name(), Point2(st.position().x(), st.position().y()), st.deadline()});
  }
  std::set<std::uint32_t> depot_ids;
  for (int i = 0; i < sc.depots_size(); ++i) {
    const auto& d = sc.depots(i);
    const auto at = static_cast<std::size_t>(i);
    if (!std::isfinite(d.position().x()) || !std::isfinite(d.position().y()))
      throw io::InputError(source, FieldPath("depots", at, "position"),
                           "expected finite coordinates");
    if (!d.is_base()) {
      if (d.id() < 1 || d.id() >= static_cast<std::uint32_t>(sim::kDepotNodeBase) ||
          !depot_ids.insert(d.id()).second)
        throw io::InputError(source, FieldPath("depots", at, "id"),
                             "expected an id unique among the depots, >= 1 and below " +
                                 std::to_string(sim::kDepotNodeBase) + ", got " +
                                 std::to_string(d.id()));
      if (!std::isfinite(d.price()) || d.price() < 0)
        throw io::InputError(source, FieldPath("depots", at, "price"),
                             "expected a price >= 0, got " + PrintNumber(d.price()));
      s.depots.push_back({d.id(), d.name(), Point2(d.position().x(), d.position().y()), d.price()});
      continue;
    }
    if (s.has_base)
      throw io::InputError(source, FieldPath("depots", static_cast<std::size_t>(i), "is_base"),
                           "expected a single base, found a second one");
    s.has_base = true;
    s.base = Point2(d.position().x(), d.position().y());
  }
  for (const auto& m : sc.mobile()) {
    sim::MobileSpec ms{m.id(),
                       m.name(),
                       m.speed(),
                       m.fuel_capacity(),
                       m.consumption_rate(),
                       m.initial_fuel(),
                       static_cast<std::int32_t>(m.start_stationary())};
    if (ms.fuel_capacity > 0 && ms.initial_fuel == 0) ms.initial_fuel = ms.fuel_capacity;
    s.mobile.push_back(ms);
  }
  const auto& r = sc.runtime();
  if (!r.mission().empty()) s.runtime.mission = r.mission();
  if (!r.variant().empty() && !sim::ParseVariant(r.variant(), &s.runtime.variant))
    throw io::InputError(source, "runtime.variant",
                         "expected \"central\" or \"decentralized\", got \"" + r.variant() + "\"");
  // Absent fields take their documented defaults; a 0 given is refused by Validate().
  if (r.has_step()) s.runtime.step = r.step();
  if (r.has_mission_time()) s.runtime.mission_time = r.mission_time();
  if (r.has_sensors_per_process()) {
    if (r.sensors_per_process() < 1)
      throw io::InputError(source, "runtime.sensors_per_process", "an integer >= 1, got 0");
    s.runtime.sensors_per_process = r.sensors_per_process();
  }
  if (r.has_step_timeout()) s.runtime.step_timeout = r.step_timeout();
  if (r.has_logger_grace()) s.runtime.logger_grace = r.logger_grace();
  for (int i = 0; i < r.faults_size(); ++i) {
    const auto& f = r.faults(i);
    sim::FaultSpec fs{f.step(), f.participant(), sim::FaultKind::kCrash, f.seconds()};
    if (!sim::ParseFaultKind(f.kind(), &fs.kind))
      throw io::InputError(source, "runtime.faults[" + std::to_string(i) + "].kind",
                           "expected crash, restart, start or pause, got \"" + f.kind() + "\"");
    s.runtime.faults.push_back(fs);
  }
  sim::SortFaults(&s.runtime.faults);
  const sim::Mission* mission = sim::FindMission(s.runtime.mission);
  if (mission == nullptr) {
    std::string names;
    for (const auto& n : sim::MissionNames()) names += (names.empty() ? "" : ", ") + n;
    throw io::InputError(source, "runtime.mission",
                         "expected one of: " + names + ", got \"" + s.runtime.mission + "\"");
  }
  ReadMissionConfig(sc, source, &s);  // the mission's own part of the scenario
  if (auto e = s.Validate()) throw io::InputError(source, ToFileIndex(*e, sensors));
  if (auto e = mission->Validate(s)) throw io::InputError(source, ToFileIndex(*e, sensors));
  return s;
}

sim::MissionSpec LoadMissionSpec(const std::string& path, std::string* json_out) {
  const std::string text = io::ReadFile(path);
  pb::Scenario sc;
  io::ParseJsonMessage(text, path, &sc);
  if (json_out) *json_out = text;
  return ToMissionSpec(sc, path);
}

}  // namespace vigil::convert
