// What the `vigil sweep` sub-commands share: the planner names, the output directory and the
// tables and plot a sweep (or a merge of shards) writes.
#include <algorithm>
#include <map>
#include <utility>

#include "tools/common/cli.h"
#include "tools/common/output.h"
#include "tools/common/plot.h"
#include "tools/common/run_summary.h"
#include "tools/vigil/cmd_sweep.h"

namespace vigil::cmd::sweep {

using sim::SweepRow;

pursuit::PlannerKind ParsePlanner(const std::string& name) {
  return name == "local" ? pursuit::PlannerKind::kLocal : pursuit::PlannerKind::kAction;
}

void AddPlannerOption(cli::ArgParser& parser, std::string* planner) {
  parser.Option("planner", "action (mobileAgentsAction, Alg. 3.7) or local (localSearch, Alg. 3.8)",
                planner);
  parser.Choices("planner", {"action", "local"});
}

void EnsureOutDir(const std::string& dir) {
  if (dir.empty()) throw cli::UsageError("--out DIR is required");
  runsum::MakeDirs(dir);
}

nlohmann::json WriteOutputs(const std::string& dir, std::vector<io::SweepTableRow> rows,
                            const std::string& plot_path) {
  std::sort(rows.begin(), rows.end(), io::SweepRowLess);
  std::vector<SweepRow> plain;
  for (const auto& r : rows) plain.push_back(r.row);
  out::WriteText(dir + "/runs.csv", io::FormatSweepTable(rows));
  const auto summary = sim::SummarizeSweep(plain);
  out::WriteText(dir + "/summary.csv", io::FormatSweepSummary(summary));
  nlohmann::json points = nlohmann::json::array();
  std::map<std::pair<double, double>, plot::Series> lines;
  for (const auto& p : summary) {
    points.push_back({{"depth", p.point.depth},
                      {"beta", p.point.beta},
                      {"gamma", p.point.gamma},
                      {"runs", p.runs},
                      {"mean_capture_index", p.mean},
                      {"sd", p.sd},
                      {"ci95", p.ci95}});
    auto& se = lines[{p.point.beta, p.point.gamma}];
    se.title =
        "(beta, gamma) = (" + io::ExactNum(p.point.beta) + ", " + io::ExactNum(p.point.gamma) + ")";
    se.style = plot::Style::kErrorBars;
    se.x.push_back(p.point.depth);
    se.y.push_back(p.mean);
    se.err.push_back(p.ci95);
  }
  plot::Figure fig;
  plot::Panel panel;
  const std::string who = rows.empty() ? "" : rows.front().scenario + ", " + rows.front().planner;
  panel.title = "Mean capture index, 95% CI (" + who + ")";
  panel.xlabel = "search depth t_search";
  panel.ylabel = "capture index";
  panel.legend = "bottom right";
  int dash = 0;
  for (auto& [key, se] : lines) {
    se.dashed = (dash++ % 2) == 1;
    panel.series.push_back(se);
  }
  fig.AddPanel(panel);
  fig.SetPanelSize(900, 550);
  fig.Save(plot_path.empty() ? dir + "/capture_index.png" : plot_path);
  return points;
}

}  // namespace vigil::cmd::sweep
