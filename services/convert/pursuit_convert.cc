#include "services/convert/pursuit_convert.h"

#include <cmath>
#include <map>

#include "services/convert/sensor_entries.h"
#include "services/io/input_error.h"
#include "services/io/json_message.h"

namespace vigil::convert {

using pursuit::PlannerKind;

double DefaultLoiterDwell(const pursuit::RoadNetwork& roads, double intruder_speed_mean) {
  return 0.5 * roads.MeanRoadLength() / intruder_speed_mean;
}

namespace {

[[noreturn]] void Fail(const std::string& file, const std::string& field,
                       const std::string& expected, const std::string& got = "") {
  throw io::InputError(file, FieldError{field, expected, got});
}

void CheckFinite(const std::string& file, const std::string& field, double v) {
  if (!std::isfinite(v)) Fail(file, field, "a finite number", PrintNumber(v));
}

}  // namespace

PursuitScenario PursuitFromScenario(const pb::Scenario& sc, const std::string& file) {
  PursuitScenario out;
  out.name = sc.name();
  out.seed = sc.seed();
  const pb::PursuitOptions& po = sc.pursuit();
  if (!sc.has_pursuit()) Fail(file, "pursuit", "a pursuit section (Section 3.3 options)", "none");

  // Nodes: stationary agents in file order, then the base, then the junctions (entries with
  // `junction: true`, road nodes without a sensor) in file order.
  std::map<std::uint32_t, int> index;
  std::vector<Point2> positions;
  std::vector<double> deadlines;
  std::vector<int> junctions;  // file indices
  for (int i = 0; i < sc.stationary_size(); ++i) {
    const auto& s = sc.stationary(i);
    const auto k = static_cast<std::size_t>(i);
    if (s.id() < 1)
      Fail(file, FieldPath("stationary", k, "id"), "an id >= 1", std::to_string(s.id()));
    if (index.count(s.id()))
      Fail(file, FieldPath("stationary", k, "id"), "a unique id", std::to_string(s.id()));
    if (!s.has_position())
      Fail(file, FieldPath("stationary", k, "position"), "a position {x, y}", "none");
    CheckFinite(file, FieldPath("stationary", k, "position.x"), s.position().x());
    CheckFinite(file, FieldPath("stationary", k, "position.y"), s.position().y());
    if (s.junction()) {
      junctions.push_back(i);
      index.emplace(s.id(), -1);  // numbered after the base, below
      continue;
    }
    index.emplace(s.id(), static_cast<int>(positions.size()));
    positions.emplace_back(s.position().x(), s.position().y());
    deadlines.push_back(s.deadline());
    out.stationary_ids.push_back(s.id());
  }
  int base_depot = -1;
  for (int d = 0; d < sc.depots_size(); ++d) {
    if (!sc.depots(d).is_base()) continue;
    if (base_depot >= 0)
      Fail(file, FieldPath("depots", static_cast<std::size_t>(d), "is_base"),
           "exactly one base depot", "a second one");
    base_depot = d;
  }
  if (base_depot < 0)
    Fail(file, "depots", "one depot with is_base = true (the base of Section 3.3)", "none");
  const auto& base = sc.depots(base_depot);
  if (!base.has_position())
    Fail(file, FieldPath("depots", static_cast<std::size_t>(base_depot), "position"),
         "a position {x, y}", "none");
  CheckFinite(file, FieldPath("depots", static_cast<std::size_t>(base_depot), "position.x"),
              base.position().x());
  CheckFinite(file, FieldPath("depots", static_cast<std::size_t>(base_depot), "position.y"),
              base.position().y());
  const int n = static_cast<int>(positions.size());
  positions.emplace_back(base.position().x(), base.position().y());
  out.stationary_ids.push_back(0);
  for (const int i : junctions) {
    const auto& s = sc.stationary(i);
    index[s.id()] = static_cast<int>(positions.size());
    positions.emplace_back(s.position().x(), s.position().y());
    out.stationary_ids.push_back(s.id());
  }
  auto node_of = [&](std::uint32_t id, const std::string& field) {
    if (id == 0) return n;
    auto it = index.find(id);
    if (it == index.end())
      Fail(file, field, "a stationary-agent id or 0 (the base)", std::to_string(id));
    return it->second;
  };

  pursuit::PursuitProblem& p = out.problem;
  p.roads = pursuit::RoadNetwork(positions, static_cast<int>(junctions.size()));
  for (int r = 0; r < sc.roads_size(); ++r) {
    const auto& road = sc.roads(r);
    const auto k = static_cast<std::size_t>(r);
    const int a = node_of(road.from(), FieldPath("roads", k, "from"));
    const int b = node_of(road.to(), FieldPath("roads", k, "to"));
    if (a == b)
      Fail(file, FieldPath("roads", k, "to"), "a node other than `from`",
           std::to_string(road.to()));
    if (!(road.length() >= 0.0) || !std::isfinite(road.length())) {
      Fail(file, FieldPath("roads", k, "length"), "a number >= 0 (0 = straight line)",
           PrintNumber(road.length()));
    }
    p.roads.AddRoad(a, b, road.length(), road.one_way());
  }
  if (sc.roads_size() == 0) Fail(file, "roads", "the road network (Section 3.3.1)", "none");
  p.roads.Finalize();
  p.deadlines = deadlines;

  for (int j = 0; j < sc.mobile_size(); ++j) {
    const auto& m = sc.mobile(j);
    const auto k = static_cast<std::size_t>(j);
    pursuit::MobileAgentSpec spec;
    spec.speed = m.speed();
    spec.fuel_capacity = m.fuel_capacity();
    spec.consumption = m.consumption_rate();
    spec.initial_fuel = m.initial_fuel();
    if (m.fuel_capacity() > 0.0 &&
        !(m.initial_fuel() >= 0.0 && m.initial_fuel() <= m.fuel_capacity())) {
      Fail(file, FieldPath("mobile", k, "initial_fuel"), "a number in [0, fuel_capacity]",
           PrintNumber(m.initial_fuel()));
    }
    spec.start_node =
        m.start_stationary() == 0
            ? -1
            : node_of(m.start_stationary(), FieldPath("mobile", k, "start_stationary"));
    p.agents.push_back(spec);
  }

  // Intruder model.
  double band = po.speed_band_sigmas() == 0.0 ? 3.0 : po.speed_band_sigmas();
  if (!(band > 0.0) || !std::isfinite(band))
    Fail(file, "pursuit.speed_band_sigmas", "a number > 0 (0 = 3)", PrintNumber(band));
  if (!(po.intruder_speed_mean() > 0.0) || !std::isfinite(po.intruder_speed_mean())) {
    Fail(file, "pursuit.intruder_speed_mean", "a number > 0",
         PrintNumber(po.intruder_speed_mean()));
  }
  if (!(po.intruder_speed_sd() > 0.0) || !std::isfinite(po.intruder_speed_sd())) {
    Fail(file, "pursuit.intruder_speed_sd", "a number > 0", PrintNumber(po.intruder_speed_sd()));
  }
  const pursuit::SpeedDistribution speed(po.intruder_speed_mean(), po.intruder_speed_sd(), band);
  p.intruder = pursuit::IntruderModel::Uniform(p.roads, speed);
  if (po.initial_size() > 0) {
    std::vector<double> initial(static_cast<std::size_t>(p.roads.node_count()), 0.0);
    for (int e = 0; e < po.initial_size(); ++e) {
      const auto& entry = po.initial(e);
      const std::string field = FieldPath("pursuit.initial", static_cast<std::size_t>(e), "");
      const int node = node_of(entry.node(), field + ".node");
      if (node == n)
        Fail(file, field + ".node", "a stationary-agent id (the intruder cannot enter at the base)",
             "0");
      if (!(entry.probability() >= 0.0) || !std::isfinite(entry.probability())) {
        Fail(file, field + ".probability", "a number >= 0", PrintNumber(entry.probability()));
      }
      initial[static_cast<std::size_t>(node)] += entry.probability();
    }
    p.intruder.SetInitial(initial);
  }
  if (po.transitions_size() > 0) {
    // Rows listed in the file replace the uniform default; other rows stay uniform.
    std::map<int, bool> cleared;
    for (int t = 0; t < po.transitions_size(); ++t) {
      const auto& tr = po.transitions(t);
      const std::string field = FieldPath("pursuit.transitions", static_cast<std::size_t>(t), "");
      const int a = node_of(tr.from(), field + ".from");
      const int b = node_of(tr.to(), field + ".to");
      if (p.roads.RoadLength(a, b) < 0.0)
        Fail(file, field + ".to", "a node joined to `from` by a road", std::to_string(tr.to()));
      if (!(tr.probability() >= 0.0) || !std::isfinite(tr.probability())) {
        Fail(file, field + ".probability", "a number >= 0", PrintNumber(tr.probability()));
      }
      if (!cleared[a]) {
        for (const auto& arc : p.roads.Arcs(a)) p.intruder.SetTransition(p.roads, a, arc.to, 0.0);
        cleared[a] = true;
      }
      p.intruder.SetTransition(p.roads, a, b, tr.probability());
    }
  }
  p.intruder.SetSpeed(speed);
  if (auto e = p.intruder.Validate(p.roads)) throw io::InputError(file, *e);
  p.intruder.Normalize();

  p.mission_time = po.mission_time();
  p.search_depth = po.search_depth();
  p.beta = po.beta();
  p.gamma = po.gamma();
  p.loiter_dwell = po.loiter_dwell() == 0.0 ? DefaultLoiterDwell(p.roads, po.intruder_speed_mean())
                                            : po.loiter_dwell();
  p.stale_time = po.stale_time() == 0.0 ? pursuit::SeedStaleTime(p.roads, speed) : po.stale_time();
  p.local_search_init =
      po.local_search_init() == 0
          ? 5
          : static_cast<int>(std::min<std::uint32_t>(po.local_search_init(), 1000000));
  p.local_search_iter = static_cast<int>(std::min<std::uint32_t>(po.local_search_iter(), 1000000));
  if (po.planner().empty() || po.planner() == "action") {
    out.planner = PlannerKind::kAction;
  } else if (po.planner() == "local") {
    out.planner = PlannerKind::kLocal;
  } else {
    Fail(file, "pursuit.planner", "\"action\" or \"local\"", "\"" + po.planner() + "\"");
  }
  out.planner_work_limit = po.planner_work_limit();
  out.planner_time_limit = po.planner_time_limit();
  if (!(out.planner_time_limit >= 0.0) || !std::isfinite(out.planner_time_limit)) {
    Fail(file, "pursuit.planner_time_limit", "a number >= 0 (seconds; 0 = none)",
         PrintNumber(out.planner_time_limit));
  }
  if (auto e = p.Validate()) throw io::InputError(file, ToFileIndex(*e, SensorEntries(sc)));
  return out;
}

PursuitScenario LoadPursuitScenario(const std::string& path) {
  pb::Scenario sc;
  io::LoadJsonMessage(path, &sc);
  return PursuitFromScenario(sc, path);
}

}  // namespace vigil::convert
