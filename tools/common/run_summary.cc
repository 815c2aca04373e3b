#include "tools/common/run_summary.h"

#include <iostream>

#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "scenario.pb.h"
#include "services/convert/runtime_convert.h"
#include "services/io/json_message.h"
#include "services/io/record_codec.h"
#include "sim/marsupial/marsupial_pair.h"
#include "sim/tours/tours_mission.h"
#include "tools/common/output.h"

namespace vigil::runsum {

sim::MissionSpec SpecOfRecording(const io::Recording& rec, const std::string& path) {
  pb::Scenario sc;
  io::ParseJsonMessage(rec.header.scenario_json(), path + " (embedded scenario)", &sc);
  sc.mutable_runtime()->set_variant(rec.header.variant());
  return convert::ToMissionSpec(sc, path + " (embedded scenario)");
}

sim::RunMetrics MetricsOfRecording(const io::Recording& rec, const sim::MissionSpec& spec) {
  sim::MetricsAccumulator acc(spec);
  sim::Envelope e;
  for (const auto& r : rec.records)
    if (io::FromRecord(r, &e)) acc.Add(e);
  return acc.Result();
}

namespace {
/// The cost rate `vigil tours` reports for a tours run that flies its schedule; 0 otherwise.
double ScheduleCostRate(const sim::MissionSpec& spec) {
  const auto* c = spec.ConfigAs<sim::ToursConfig>();
  if (c == nullptr || c->plan != "tours") return 0.0;
  try {
    return sim::SolveScheduleRoute(spec, 0.0).cost_rate;
  } catch (const std::exception&) {
    return 0.0;
  }
}
std::string Fixed(double v, int p = 3) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(p) << v;
  return s.str();
}
std::string EndText(const io::Recording& rec) {
  if (rec.has_end) return rec.end.reason();
  return rec.torn ? "no end record (torn tail at byte " + std::to_string(rec.torn_at) + ")"
                  : "no end record (logger stopped early)";
}
}  // namespace

double SteppingSeconds(const io::Recording& rec) {
  std::int64_t first = 0, last = 0;
  int clocks = 0;
  for (const auto& r : rec.records) {
    if (!r.has_clock()) continue;
    if (clocks++ == 0) first = r.wall_ns();
    last = r.wall_ns();
  }
  return clocks < 2 ? 0.0 : static_cast<double>(last - first) * 1e-9;
}

void PrintSummary(std::ostream& os, const sim::MissionSpec& spec, const sim::RunMetrics& m,
                  const io::Recording& rec, const Timing& t) {
  double fuel = 0.0;
  std::uint32_t refuels = 0;
  for (const auto& a : m.agents) fuel += a.fuel_used, refuels += a.refuels;
  os << "run: " << spec.name << " (" << rec.header.mission() << ", " << rec.header.variant() << ", "
     << rec.header.transport() << ", seed " << spec.seed << ")\n"
     << "  ended:            " << EndText(rec) << " after " << m.steps
     << " steps, t = " << Fixed(m.mission_time) << "\n"
     << "  missed deadlines: " << m.missed_deadlines << "\n"
     << "  worst slack:      " << Fixed(m.worst_slack) << "\n"
     << "  fuel used:        " << Fixed(fuel) << "   refuels: " << refuels << "\n";
  if (!m.purchases.empty()) {
    double bought = 0.0;
    for (const auto& p : m.purchases) bought += p.amount;
    os << "  fuel bought:      " << Fixed(bought) << " in " << m.purchases.size()
       << " purchases at depots, cost " << Fixed(m.fuel_cost)
       << "   periodic cost rate: " << Fixed(m.PeriodicCostRate(), 4) << "\n";
    if (const double rate = ScheduleCostRate(spec); rate > 0)
      os << "  schedule's rate:  " << Fixed(rate, 4) << " (vigil tours, 3.35)\n";
  }
  if (!m.sensing.empty()) {
    os << "  sensing (fused, classified against each site's threshold, scored against the truth):\n"
       << "     site  false alarms  (rate / model)      missed  (rate / model)  mean age  "
          "uncollected\n";
    for (const auto& s : m.sensing) {
      char line[200];
      std::snprintf(
          line, sizeof line,
          "  %7u  %5llu/%-6llu (%.4f / %.4f)  %4llu/%-4llu (%.4f / %.4f)  %8.3f  %6llu\n", s.id,
          static_cast<unsigned long long>(s.false_alarms),
          static_cast<unsigned long long>(s.absent),
          s.absent ? static_cast<double>(s.false_alarms) / static_cast<double>(s.absent) : 0.0,
          s.model_false_alarm, static_cast<unsigned long long>(s.missed),
          static_cast<unsigned long long>(s.present),
          s.present ? static_cast<double>(s.missed) / static_cast<double>(s.present) : 0.0,
          s.model_miss, s.detections ? s.age_sum / static_cast<double>(s.detections) : 0.0,
          static_cast<unsigned long long>(s.uncollected));
      os << line;
    }
  }
  if (spec.ConfigAs<sim::MarsupialPairConfig>() != nullptr) {
    const auto& solved = sim::SolvedPair(*spec.ConfigAs<sim::MarsupialPairConfig>());
    os << "  marsupial pair:   ";
    if (m.pair_reached)
      os << "I_f reached at t_f = " << Fixed(m.pair_final_time, 5)
         << ", J = " << Fixed(m.pair_cost, 6);
    else
      os << "I_f not reached by the end of the run";
    os << "   (vigil marsupial: t_f = " << Fixed(solved.trajectory.final_time, 5)
       << ", J = " << Fixed(solved.cost, 6)
       << ", release at t = " << Fixed(solved.trajectory.alpha, 5) << ")\n";
  }
  if (m.intruders > 0)
    os << "  intruders:        " << m.intruders << "   captured: " << m.captured
       << "   reached the base: " << m.lost << "   capture index: " << Fixed(m.CaptureIndex())
       << "\n";
  if (t.wall_seconds > 0)
    os << "  wall time:        " << Fixed(t.wall_seconds)
       << " s   steps/s: " << Fixed(static_cast<double>(t.steps) / t.wall_seconds, 1) << "\n";
  if (t.stepping_seconds > 0)
    os << "  lock-step loop:   " << Fixed(t.stepping_seconds)
       << " s   steps/s: " << Fixed(static_cast<double>(t.steps) / t.stepping_seconds, 1)
       << "   (Clock 0 to the final Clock; the wall time adds start-up and teardown)\n";
  os << "  stationary  visits  idle_mean  idle_max  worst_slack  missed\n";
  for (const auto& s : m.stationary) {
    char line[160];
    std::snprintf(line, sizeof line, "  %10u  %6u  %9.3f  %8.3f  %11.3f  %6u\n", s.id, s.visits,
                  s.idle_mean, s.idle_max, s.worst_slack, s.missed);
    os << line;
  }
  if (m.refused_commands > 0)
    os << "  refused commands: " << m.refused_commands << " (naming no node; not flown)\n";
  os << "  agent  distance  fuel_used  refuels  out_of_fuel\n";
  for (const auto& a : m.agents) {
    char line[160];
    std::snprintf(line, sizeof line, "  %5u  %8.3f  %9.3f  %7u  %s\n", a.id, a.distance,
                  a.fuel_used, a.refuels, a.out_of_fuel ? "yes" : "no");
    os << line;
  }
}

nlohmann::json SummaryJson(const sim::MissionSpec& spec, const sim::RunMetrics& m,
                           const io::Recording& rec, const Timing& t) {
  nlohmann::json j;
  double fuel = 0.0;
  std::uint32_t refuels = 0;
  for (const auto& a : m.agents) fuel += a.fuel_used, refuels += a.refuels;
  j["scenario"] = spec.name;
  j["variant"] = rec.header.variant();
  j["transport"] = rec.header.transport();
  j["seed"] = spec.seed;
  j["ended"] = EndText(rec);
  j["complete"] = rec.has_end && rec.end.reason() == "completed";
  j["steps"] = m.steps;
  j["mission_time"] = m.mission_time;
  j["missed_deadlines"] = m.missed_deadlines;
  j["intruders"] = m.intruders;
  j["captured"] = m.captured;
  j["reached_base"] = m.lost;
  j["capture_index"] = m.CaptureIndex();
  j["worst_slack"] = m.worst_slack;
  j["fuel_used"] = fuel;
  j["refuels"] = refuels;
  j["out_of_fuel"] = m.out_of_fuel;
  j["refused_commands"] = m.refused_commands;
  j["purchases"] = m.purchases.size();
  j["fuel_cost"] = m.fuel_cost;
  j["periodic_cost_rate"] = m.PeriodicCostRate();
  j["schedule_cost_rate"] = ScheduleCostRate(spec);
  if (const auto* pair = spec.ConfigAs<sim::MarsupialPairConfig>()) {
    const auto& solved = sim::SolvedPair(*pair);
    j["marsupial_pair"] = {
        {"reached", m.pair_reached},  {"final_time", m.pair_final_time},
        {"cost", m.pair_cost},        {"solver_final_time", solved.trajectory.final_time},
        {"solver_cost", solved.cost}, {"release_time", solved.trajectory.alpha}};
  }
  for (const auto& s : m.sensing)
    j["sensing"].push_back(
        {{"id", s.id},
         {"absent", s.absent},
         {"false_alarms", s.false_alarms},
         {"present", s.present},
         {"missed", s.missed},
         {"detections", s.detections},
         {"mean_age", s.detections ? s.age_sum / static_cast<double>(s.detections) : 0.0},
         {"model_false_alarm", s.model_false_alarm},
         {"model_miss", s.model_miss},
         {"uncollected", s.uncollected}});
  j["all_visited"] = m.AllVisited();
  j["wall_seconds"] = t.wall_seconds;
  j["steps_per_second"] = t.wall_seconds > 0 ? static_cast<double>(t.steps) / t.wall_seconds : 0.0;
  j["stepping_seconds"] = t.stepping_seconds;
  j["stepping_steps_per_second"] =
      t.stepping_seconds > 0 ? static_cast<double>(t.steps) / t.stepping_seconds : 0.0;
  for (const auto& s : m.stationary)
    j["stationary"].push_back({{"id", s.id},
                               {"visits", s.visits},
                               {"idle_mean", s.idle_mean},
                               {"idle_max", s.idle_max},
                               {"worst_slack", s.worst_slack},
                               {"missed", s.missed}});
  for (const auto& a : m.agents)
    j["agents"].push_back({{"id", a.id},
                           {"distance", a.distance},
                           {"fuel_used", a.fuel_used},
                           {"refuels", a.refuels},
                           {"out_of_fuel", a.out_of_fuel}});
  return j;
}

void WriteManifest(const std::string& dir, const std::string& scenario_path,
                   const pb::RecordingHeader& header,
                   const std::vector<std::pair<std::string, std::string>>& processes,
                   const nlohmann::json& outcome) {
  nlohmann::json j;
  j["scenario"] = scenario_path;
  j["scenario_sha256"] = header.scenario_sha256();
  j["seed"] = header.seed();
  j["variant"] = header.variant();
  j["mission"] = header.mission();
  j["transport"] = header.transport();
  j["build_revision"] = header.build_revision();
  j["recording"] = "run.vrec";
  for (const auto& [name, cmd] : processes)
    j["processes"].push_back({{"name", name}, {"command", cmd}});
  j["outcome"] = outcome;
  j["success"] = outcome.value("success", false);
  out::WriteJson(dir + "/manifest.json", j);
}

void WriteFailureManifest(const std::string& dir, const std::string& scenario_path,
                          const pb::RecordingHeader& header, const std::string& process,
                          const std::string& error) {
  try {
    WriteManifest(dir, scenario_path, header, {{process, ""}},
                  {{"success", false}, {"ended", "recording failed"}, {"error", error}});
  } catch (const std::exception& e) {
    std::cerr << "manifest.json not written either: " << e.what() << "\n";
  }
}

void MakeDirs(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir + ": cannot create directory: " + ec.message());
}

}  // namespace vigil::runsum
