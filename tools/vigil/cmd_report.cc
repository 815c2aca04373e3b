// `vigil report RUN.vrec --out DIR`: the metrics of a recorded run (table, report.json) and its
// plots: slack of every stationary agent, agent tracks on the map, fuel over time.
#include <algorithm>
#include <iostream>
#include <map>
#include <sstream>

#include "services/io/record_codec.h"
#include "sim/marsupial/marsupial_pair.h"
#include "tools/common/cli.h"
#include "tools/common/output.h"
#include "tools/common/plot.h"
#include "tools/common/run_summary.h"
#include "tools/vigil/command.h"

namespace vigil::cmd {
namespace {

int Report(const std::vector<std::string>& args) {
  cli::ArgParser p("vigil report", "metrics and plots of a recorded run");
  std::string file, out_dir = "out/report", json_path;
  p.Positional("RUN.vrec", "recording", &file);
  p.Option("out", "output directory (report.json, slack.png, tracks.png, fuel.png)", &out_dir);
  p.Option("json", "also write the metrics here", &json_path);
  bool salvage = false;
  p.Switch("salvage", "report on a damaged recording: skip the records whose checksums fail",
           &salvage);
  p.Parse(args);
  const auto rec =
      io::ReadRecording(file, salvage ? io::ReadMode::kSalvage : io::ReadMode::kStrict);
  if (rec.damage)
    std::cout << "warning: " << file << " is damaged (first bad record at byte "
              << rec.damage->offset << "); reporting on the " << rec.records.size()
              << " records that check\n";
  const auto spec = runsum::SpecOfRecording(rec, file);
  const auto metrics = runsum::MetricsOfRecording(rec, spec);
  runsum::MakeDirs(out_dir);
  runsum::PrintSummary(std::cout, spec, metrics, rec, {});

  std::vector<plot::Series> slack(spec.stationary.size()), tracks, fuel;
  std::map<std::uint32_t, std::size_t> agent_index;
  std::vector<double> latencies_us;
  sim::Envelope e;
  for (std::size_t i = 0; i < spec.stationary.size(); ++i) {
    slack[i].title = "stationary " + std::to_string(spec.stationary[i].id);
  }
  for (const auto& r : rec.records) {
    if (!io::FromRecord(r, &e)) continue;
    if (const auto* w = std::get_if<sim::WorldState>(&e.payload)) {
      for (std::size_t i = 0; i < w->slack.size() && i < slack.size(); ++i)
        slack[i].x.push_back(w->time), slack[i].y.push_back(w->slack[i]);
    } else if (const auto* a = std::get_if<sim::AgentState>(&e.payload)) {
      auto [it, fresh] = agent_index.emplace(a->agent, tracks.size());
      if (fresh) {  // named as the scenario names the agent ("carrier", "uav1"), else by id
        const sim::MobileSpec* m = spec.Mobile(a->agent);
        const std::string name = m != nullptr && !m->name.empty()
                                     ? m->name + " (" + std::to_string(a->agent) + ")"
                                     : "agent " + std::to_string(a->agent);
        tracks.push_back({name});
        fuel.push_back({name});
      }
      tracks[it->second].x.push_back(a->x), tracks[it->second].y.push_back(a->y);
      fuel[it->second].x.push_back(e.time), fuel[it->second].y.push_back(a->fuel);
      if (a->command_latency_ns > 0 && (latencies_us.empty() || true))
        latencies_us.push_back(a->command_latency_ns / 1e3);
    }
  }
  // command_latency_ns repeats in every state until the next command: keep distinct values.
  latencies_us.erase(std::unique(latencies_us.begin(), latencies_us.end()), latencies_us.end());
  nlohmann::json j = runsum::SummaryJson(spec, metrics, rec, {});
  if (!latencies_us.empty()) {
    std::sort(latencies_us.begin(), latencies_us.end());
    const auto q = [&](double f) {
      return latencies_us[static_cast<std::size_t>(f * (latencies_us.size() - 1))];
    };
    std::cout << "  planner->agent command latency: median " << q(0.5) << " us, p99 " << q(0.99)
              << " us (" << latencies_us.size() << " commands)\n";
    j["command_latency_us"] = {
        {"median", q(0.5)}, {"p99", q(0.99)}, {"count", latencies_us.size()}};
  }
  {
    plot::Figure f("slack time of every stationary agent (" + rec.header.variant() + ")");
    plot::Panel& panel = f.AddPanel({"", "time", "slack x_i(t)", {}});
    panel.series = slack;
    plot::Series zero{"deadline (0)", plot::Style::kLines, {0, metrics.mission_time}, {0, 0}};
    zero.color = "red", zero.dashed = true;
    panel.series.push_back(zero);
    f.Save(out_dir + "/slack.png");
  }
  {
    plot::Figure f("agent tracks");
    plot::Panel& panel = f.AddPanel({"", "x", "y", {}});
    panel.equal_axes = true;
    panel.series = tracks;
    plot::Series nodes{"stationary agents", plot::Style::kPoints}, labels{"", plot::Style::kLabels};
    // Labels sit beside their point, at 2 % of the map's extent.
    double lo_x = 0, hi_x = 0, lo_y = 0, hi_y = 0;
    for (const auto& s : spec.stationary) {
      lo_x = std::min(lo_x, s.position.x()), hi_x = std::max(hi_x, s.position.x());
      lo_y = std::min(lo_y, s.position.y()), hi_y = std::max(hi_y, s.position.y());
    }
    const double offset = 0.02 * std::max({hi_x - lo_x, hi_y - lo_y, 1e-9});
    for (const auto& s : spec.stationary) {
      nodes.x.push_back(s.position.x()), nodes.y.push_back(s.position.y());
      labels.x.push_back(s.position.x() + offset), labels.y.push_back(s.position.y() + offset);
      labels.labels.push_back(std::to_string(s.id));
    }
    nodes.color = "black", nodes.point_size = 1.5;
    panel.series.push_back(nodes);
    panel.series.push_back(labels);
    if (spec.has_base) {
      plot::Series base{"base", plot::Style::kPoints, {spec.base.x()}, {spec.base.y()}};
      base.point_type = 5, base.point_size = 2, base.color = "red";
      panel.series.push_back(base);
    }
    if (const auto* pair = spec.ConfigAs<sim::MarsupialPairConfig>()) {  // Chapter 5
      const Point2 release = sim::SolvedPair(*pair).trajectory.ReleasePoint();
      plot::Series r{"release point", plot::Style::kPoints, {release.x()}, {release.y()}};
      r.point_type = 9, r.point_size = 2.5, r.color = "dark-green";
      panel.series.push_back(r);
    }
    if (!spec.depots.empty()) {  // priced depots (§3.2): squares, labelled with their price
      plot::Series depots{"depots (price)", plot::Style::kPoints}, prices{"", plot::Style::kLabels};
      for (const auto& d : spec.depots) {
        depots.x.push_back(d.position.x()), depots.y.push_back(d.position.y());
        prices.x.push_back(d.position.x()), prices.y.push_back(d.position.y());
        std::ostringstream label;
        label << "  " << (d.name.empty() ? "D" + std::to_string(d.id) : d.name) << " (" << d.price
              << ")";
        prices.labels.push_back(label.str());
      }
      depots.point_type = 5, depots.point_size = 2, depots.color = "dark-orange";
      panel.series.push_back(depots);
      panel.series.push_back(prices);
    }
    f.Save(out_dir + "/tracks.png");
  }
  {
    plot::Figure f("fuel on board");
    plot::Panel& panel = f.AddPanel({"", "time", "fuel", {}});
    panel.series = fuel;
    if (!metrics.purchases.empty()) {
      // Purchases at the priced depots: where the level jumps, and what they cost over time.
      plot::Series bought{"purchases", plot::Style::kPoints}, paid{"fuel cost paid"};
      double total = 0.0;
      paid.x.push_back(0.0), paid.y.push_back(0.0);
      for (const auto& buy : metrics.purchases) {
        bought.x.push_back(buy.time), bought.y.push_back(buy.amount);
        paid.x.push_back(buy.time), paid.y.push_back(total);
        total += buy.cost;
        paid.x.push_back(buy.time), paid.y.push_back(total);
      }
      paid.x.push_back(metrics.mission_time), paid.y.push_back(total);
      bought.title = "fuel bought (per purchase)";
      bought.color = "dark-orange";
      plot::Panel& cost = f.AddPanel({"", "time", "fuel bought / cost paid", {}});
      cost.series = {bought, paid};
    }
    f.Save(out_dir + "/fuel.png");
  }
  j["success"] = true;
  out::WriteJson(out_dir + "/report.json", j);
  if (!json_path.empty()) out::WriteJson(json_path, j);
  std::cout << "report: " << out_dir << "/{report.json,slack.png,tracks.png,fuel.png}\n";
  return 0;
}

}  // namespace
VIGIL_COMMAND("report", "metrics and plots (slack, tracks, fuel) of a recording", &Report);
}  // namespace vigil::cmd
