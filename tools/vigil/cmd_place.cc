// `vigil place`: places stationary agents on a weighted digraph by Fisher information,
// misclassification or penalty (seed §4.3), sets their revisit deadlines from recurrence times
// (§4.5), draws the graph with the placement (Figs 4.2, 4.3) and can write a vigil scenario.
// `vigil place study` is the Monte Carlo of §4.6 (place_study.cc).
#include <cstdio>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "core/placement/solver.h"
#include "core/placement/study.h"
#include "services/convert/placement_convert.h"
#include "services/convert/runtime_convert.h"
#include "services/io/input_error.h"
#include "services/io/json_message.h"
#include "services/os/scoped_interrupt.h"
#include "tools/common/cli.h"
#include "tools/common/output.h"
#include "tools/common/plot.h"
#include "tools/vigil/command.h"
#include "tools/vigil/place_study.h"

namespace vigil::cmd {
namespace {

using namespace placement;

struct Scheme {
  Objective objective;
  convert::PlacementInput input;
  std::vector<double> priors;
  PlacementResult result;
  std::vector<std::pair<int, std::uint32_t>> covered;
};

std::string Agents(const convert::PlacementInput& in, std::uint32_t mask) {
  std::string s;
  for (std::size_t j = 0; j < in.agent_names.size(); ++j)
    if (mask & (1u << j)) s += (s.empty() ? "" : "+") + in.agent_names[j];
  return s;
}

std::string Letter(Objective o) {
  return o == Objective::kFisher ? "F" : o == Objective::kMisclassification ? "M" : "P";
}

/// The graph with its nodes, directed edges (offset sideways so both directions show) and the
/// placements as "F_{A}" labels at nodes and edge midpoints, as in the seed's Figs 4.2 and 4.3.
void DrawPlacement(const std::vector<Scheme>& schemes, const std::string& estimator,
                   const std::string& path) {
  const auto& in = schemes.front().input;
  const auto& g = in.problem.graph;
  const auto& pos = g.positions;
  Eigen::Vector2d lo = pos.front(), hi = pos.front();
  for (const auto& q : pos) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  const double scale = std::max(1e-9, (hi - lo).norm());
  plot::Panel panel;
  panel.title = (in.name.empty() ? std::string("placement") : in.name) + " (" + estimator + ")";
  panel.xlabel = "x";
  panel.ylabel = "y";
  panel.equal_axes = true;
  panel.legend = "outside right top";
  const double pad = 0.12 * scale;
  panel.xmin = lo.x() - pad, panel.xmax = hi.x() + pad, panel.ymin = lo.y() - pad,
  panel.ymax = hi.y() + pad;

  std::map<int, std::string> text;  // location -> "F_{A} M_{B}"
  for (const auto& s : schemes) {
    for (const auto& [loc, mask] : s.covered) {
      auto& t = text[loc];
      t += (t.empty() ? "" : " ") + Letter(s.objective) + "_{" + Agents(in, mask) + "}";
    }
  }
  plot::Series edges{
      .title = "edge i->j", .style = plot::Style::kVectors, .color = "#8c8c8c", .width = 1.0};
  plot::Series covered_edges{.title = "edge with agents",
                             .style = plot::Style::kVectors,
                             .color = "#d62728",
                             .width = 2.5};
  plot::Series where{.title = "", .style = plot::Style::kLabels};
  const double off = 0.012 * scale, shorten = 0.035 * scale;
  for (std::size_t k = 0; k < g.edges.size(); ++k) {
    const auto& e = g.edges[k];
    const Eigen::Vector2d a = pos[static_cast<std::size_t>(e.from)];
    const Eigen::Vector2d b = pos[static_cast<std::size_t>(e.to)];
    const double len = std::max(1e-12, (b - a).norm());
    const Eigen::Vector2d d = (b - a) / len, nrm(-d.y(), d.x());
    const Eigen::Vector2d s = a + d * shorten + nrm * off;
    const Eigen::Vector2d v = (b - a) - 2.0 * d * shorten;
    const int l = g.num_nodes + static_cast<int>(k);
    auto& series = text.count(l) ? covered_edges : edges;
    series.x.push_back(s.x()), series.y.push_back(s.y());
    series.dx.push_back(v.x()), series.dy.push_back(v.y());
    if (text.count(l)) {
      const Eigen::Vector2d m = 0.5 * (a + b) + nrm * 4.0 * off;
      where.x.push_back(m.x()), where.y.push_back(m.y()), where.labels.push_back(text[l]);
    }
  }
  plot::Series nodes{
      .title = "node (pi_i)", .style = plot::Style::kPoints, .color = "#1f77b4", .point_size = 2.5};
  plot::Series names{.title = "", .style = plot::Style::kLabels};
  const Eigen::VectorXd pi = StationaryDistribution(g.TransitionMatrix());
  for (int i = 0; i < g.num_nodes; ++i) {
    const auto& q = pos[static_cast<std::size_t>(i)];
    nodes.x.push_back(q.x()), nodes.y.push_back(q.y());
    char buf[64];
    std::snprintf(buf, sizeof buf, "%u (%.3f)", in.node_ids[static_cast<std::size_t>(i)], pi(i));
    names.x.push_back(q.x()), names.y.push_back(q.y()), names.labels.push_back(buf);
    if (text.count(i)) {
      where.x.push_back(q.x()), where.y.push_back(q.y() - 0.07 * scale);
      where.labels.push_back(text[i]);
    }
  }
  panel.series = {edges, covered_edges, nodes, names, where};
  plot::Figure fig;
  fig.SetPanelSize(1000, 800);
  fig.AddPanel(panel);
  fig.Save(path);
}

nlohmann::json SchemeJson(const Scheme& s, const std::vector<double>& recurrence) {
  const auto& in = s.input;
  const auto locations = in.problem.graph.Locations();
  nlohmann::json j;
  j["objective"] = ObjectiveName(s.objective);
  j["status"] = std::string(SolveStatusName(s.result.status));
  j["message"] = s.result.message;
  j["value"] = s.result.value;
  j["evaluations"] = s.result.stats.nodes_expanded;
  j["wall_seconds"] = s.result.stats.wall_seconds;
  j["tie_count"] = s.result.tie_count;
  for (std::size_t a = 0; a < s.result.assignment.size(); ++a) {
    const int l = s.result.assignment[a];
    j["placement"].push_back(
        {{"agent", in.agent_names[a]},
         {"variance", in.problem.variances[a]},
         {"location", convert::LocationLabel(in, locations[static_cast<std::size_t>(l)])},
         {"location_index", l}});
  }
  for (const auto& t : s.result.ties) {
    nlohmann::json tie = nlohmann::json::array();
    for (int l : t)
      tie.push_back(convert::LocationLabel(in, locations[static_cast<std::size_t>(l)]));
    j["ties"].push_back(tie);
  }
  const PlacementEvaluator ev(in.problem);
  for (const auto& [l, mask] : s.covered) {
    j["deadlines"].push_back(
        {{"location", convert::LocationLabel(in, locations[static_cast<std::size_t>(l)])},
         {"agents", Agents(in, mask)},
         {"prior", s.priors[static_cast<std::size_t>(l)]},
         {"combined_variance", ev.CombinedVariance(mask)},
         {"deadline", recurrence[static_cast<std::size_t>(l)]}});
  }
  return j;
}

void PrintScheme(const Scheme& s, SolverKind solver, const std::vector<double>& recurrence) {
  const auto& in = s.input;
  const auto locations = in.problem.graph.Locations();
  const PlacementEvaluator ev(in.problem);
  std::printf("\n%s (%s, %s): %s = %.10g\n  %s; %.3f s\n", ObjectiveName(s.objective).c_str(),
              SolverName(solver).c_str(), std::string(SolveStatusName(s.result.status)).c_str(),
              s.objective == Objective::kFisher ? "Fisher information (4.34)"
              : s.objective == Objective::kMisclassification
                  ? "probability of misclassification (4.38)"
                  : "penalty (4.42)",
              s.result.value, s.result.message.c_str(), s.result.stats.wall_seconds);
  std::printf("  %-6s %10s  %s\n", "agent", "variance", "location");
  for (std::size_t a = 0; a < s.result.assignment.size(); ++a) {
    std::printf(
        "  %-6s %10.4g  %s\n", in.agent_names[a].c_str(), in.problem.variances[a],
        convert::LocationLabel(in, locations[static_cast<std::size_t>(s.result.assignment[a])])
            .c_str());
  }
  std::printf("  %-12s %-8s %8s %12s %14s\n", "location", "agents", "prior", "comb. var.",
              "deadline r=b");
  for (const auto& [l, mask] : s.covered) {
    std::printf("  %-12s %-8s %8.4f %12.4g %14.4f\n",
                convert::LocationLabel(in, locations[static_cast<std::size_t>(l)]).c_str(),
                Agents(in, mask).c_str(), s.priors[static_cast<std::size_t>(l)],
                ev.CombinedVariance(mask), recurrence[static_cast<std::size_t>(l)]);
  }
  if (s.result.tie_count > 1) {
    std::printf(
        "  tied optima (within the tolerance %g): %llu; shown: the most Fisher information, then "
        "the lexicographically first\n",
        in.problem.tie_tolerance, static_cast<unsigned long long>(s.result.tie_count));
    for (std::size_t t = 0; t < s.result.ties.size() && t < 5; ++t) {
      std::string line;
      for (int l : s.result.ties[t])
        line += (line.empty() ? "" : ", ") +
                convert::LocationLabel(in, locations[static_cast<std::size_t>(l)]);
      std::printf("    [%s]\n", line.c_str());
    }
  }
}

int RunPlace(const std::vector<std::string>& args) {
  if (!args.empty() && args[0] == "study") return RunPlaceStudy({args.begin() + 1, args.end()});
  cli::ArgParser p(
      "vigil place",
      "place stationary agents on a graph and set their revisit deadlines (seed Ch. 4); "
      "`vigil place study --help` for the Monte Carlo of §4.6");
  std::string graph_path, objective = "fisher", estimator = "mle", solver = "exhaustive";
  std::string plot_path, scenario_path, json_path, template_path;
  std::vector<double> agents;
  int k = 2;
  int walk = 0;
  std::uint64_t walk_seed = 1;
  double time_limit = 0.0;
  p.Positional("GRAPH.json", "the graph, Markov model and sensors (idl/proto/placement.proto)",
               &graph_path);
  p.Option("agents", "sensor variances of the agents, e.g. 50.68,32.81,75.35 (default: the file's)",
           &agents);
  p.Option("objective", "placement objective; all = the three schemes side by side", &objective);
  p.Choices("objective", {"fisher", "misclassification", "penalty", "all"});
  p.Option("estimator", "fusion of colocated agents: maximum likelihood or a posteriori",
           &estimator);
  p.Choices("estimator", {"mle", "map"});
  p.Option("solver", "exhaustive (exact), greedy, or kopt (from the greedy placement)", &solver);
  p.Choices("solver", {"exhaustive", "greedy", "kopt"});
  p.Option("k", "k-opt: most agents moved in one move", &k);
  p.Option("time-limit", "seconds the solver may run (0 = no limit)", &time_limit);
  p.Option("plot", "draw the graph with the placement (.png or .svg)", &plot_path);
  p.Option("write-scenario", "write a vigil scenario with the agents and deadlines",
           &scenario_path);
  p.Option("template",
           "--write-scenario: a scenario whose mobile agents, base and mission sections the "
           "written file keeps (e.g. sim/scenarios/visitation-team.json), so vigil launch runs it",
           &template_path);
  p.Option("walk",
           "also walk the roaming object this many steps over each placement and print its false "
           "alarms, missed detections and detection age (Table 4.3 of the study, §4.6.2)",
           &walk);
  p.Option("walk-seed", "seed of --walk", &walk_seed);
  p.Option("json", "write the result as JSON", &json_path);
  p.Parse(args);
  if (walk < 0) throw cli::UsageError("--walk must be >= 0");
  if (!template_path.empty() && scenario_path.empty())
    throw cli::UsageError("--template needs --write-scenario");
  if (k < 1) throw cli::UsageError("--k must be >= 1");
  if (time_limit < 0) throw cli::UsageError("--time-limit must be >= 0");
  if (!scenario_path.empty() && objective == "all") {
    throw cli::UsageError("--write-scenario needs one --objective, not all");
  }
  const Estimator est = estimator == "mle" ? Estimator::kMle : Estimator::kMap;
  const SolverKind kind = solver == "exhaustive" ? SolverKind::kExhaustive
                          : solver == "greedy"   ? SolverKind::kGreedy
                                                 : SolverKind::kKOpt;
  std::vector<Objective> objectives;
  if (objective == "fisher" || objective == "all") objectives.push_back(Objective::kFisher);
  if (objective == "misclassification" || objective == "all")
    objectives.push_back(Objective::kMisclassification);
  if (objective == "penalty" || objective == "all") objectives.push_back(Objective::kPenalty);

  const pb::PlacementGraph file = convert::LoadPlacementGraph(graph_path);
  std::vector<Scheme> schemes;
  const ScopedInterrupt ctrl_c;  // Ctrl-C: report the best placements so far, exit 130
  for (Objective o : objectives) {
    Scheme s{o, convert::ToPlacementInput(file, graph_path, agents, est, o), {}, {}, {}};
    const StopCondition stop = StopCondition::AnyOf(
        {time_limit > 0 ? StopCondition::AfterSeconds(time_limit) : StopCondition(),
         ctrl_c.stop()});
    SolverOptions options;
    options.kind = kind;
    options.k = k;
    s.result = Solve(s.input.problem, options, stop);
    if (s.result.status == SolveStatus::kInvalid) throw std::runtime_error(s.result.message);
    const PlacementEvaluator ev(s.input.problem);
    s.priors = ev.priors();
    s.covered = ev.Covered(s.result.assignment);
    schemes.push_back(std::move(s));
  }
  const auto& in = schemes.front().input;
  const auto& graph = in.problem.graph;
  const std::vector<double> recurrence = LocationRecurrenceTimes(graph);
  const Eigen::VectorXd pi = StationaryDistribution(graph.TransitionMatrix());
  std::printf("%s: %d nodes, %zu edges, %d locations, %d agents, estimator %s%s\n",
              in.name.empty() ? graph_path.c_str() : in.name.c_str(), graph.num_nodes,
              graph.edges.size(), graph.num_nodes + static_cast<int>(graph.edges.size()),
              in.problem.NumAgents(), estimator.c_str(),
              in.problem.allow_colocation ? ", colocation allowed" : ", no colocation");
  std::printf("stationary distribution (4.2):");
  for (int i = 0; i < graph.num_nodes; ++i)
    std::printf(" %u:%.4f", in.node_ids[static_cast<std::size_t>(i)], pi(i));
  std::printf("\n");
  for (const auto& s : schemes) PrintScheme(s, kind, recurrence);
  std::vector<WalkMetrics> walks;
  if (walk > 0) {
    std::printf("\nwalk of the roaming object (§4.6.2, %d steps, seed %llu):\n", walk,
                static_cast<unsigned long long>(walk_seed));
    std::printf("  %-18s  %-28s  %-28s  %s\n", "objective", "false alarms (rate +/- 95 %)",
                "missed (rate +/- 95 %)", "mean age");
    for (const auto& s : schemes) {
      const PlacementEvaluator ev(s.input.problem);
      walks.push_back(WalkPlacement(ev, s.result.assignment, walk, walk_seed));
      const WalkMetrics& w = walks.back();
      const Proportion fa = ProportionOf(w.false_alarms, w.absent);
      const Proportion md = ProportionOf(w.misses, w.passages);
      std::printf("  %-18s  %6llu/%-7llu %.4f +/- %.4f  %5llu/%-6llu %.4f +/- %.4f  %.3f\n",
                  ObjectiveName(s.objective).c_str(),
                  static_cast<unsigned long long>(w.false_alarms),
                  static_cast<unsigned long long>(w.absent), fa.p, fa.half_width,
                  static_cast<unsigned long long>(w.misses),
                  static_cast<unsigned long long>(w.passages), md.p, md.half_width, w.mean_age);
    }
  }

  if (!plot_path.empty()) {
    DrawPlacement(schemes, estimator, plot_path);
    std::printf("\nplot: %s\n", plot_path.c_str());
  }
  if (!scenario_path.empty()) {
    pb::Scenario scenario = convert::ToScenario(in, schemes.front().result.assignment, recurrence);
    if (!template_path.empty()) {
      pb::Scenario tmpl;
      io::LoadJsonMessage(template_path, &tmpl);
      scenario = convert::MergeIntoTemplate(scenario, tmpl);
      // Refuse, before anything is written, a mission the runtime would refuse.
      try {
        (void)convert::ToMissionSpec(scenario, scenario_path);
      } catch (const io::InputError& e) {
        throw io::InputError(template_path, "",
                             std::string("the placement in this template is not a mission vigil "
                                         "launch accepts: ") +
                                 e.what());
      }
    }
    io::WriteFileAtomic(scenario_path, io::ToJson(scenario));
    std::printf("scenario: %s (agents on edges sit at the edge's midpoint)\n",
                scenario_path.c_str());
  }
  bool success = true;
  for (const auto& s : schemes) success = success && s.result.HasAnswer();
  if (!json_path.empty()) {
    nlohmann::json doc;
    doc["success"] = success;
    doc["graph"] = graph_path;
    doc["estimator"] = estimator;
    doc["solver"] = solver;
    doc["stationary_distribution"] = std::vector<double>(pi.data(), pi.data() + pi.size());
    for (std::size_t i = 0; i < schemes.size(); ++i) {
      nlohmann::json j = SchemeJson(schemes[i], recurrence);
      if (i < walks.size())
        j["walk"] = {{"steps", walk},
                     {"seed", walk_seed},
                     {"absent", walks[i].absent},
                     {"false_alarms", walks[i].false_alarms},
                     {"false_alarm_rate", walks[i].false_alarm_rate},
                     {"passages", walks[i].passages},
                     {"misses", walks[i].misses},
                     {"miss_rate", walks[i].miss_rate},
                     {"mean_age", walks[i].mean_age}};
      doc["schemes"].push_back(j);
    }
    out::WriteJson(json_path, doc);
  }
  if (ctrl_c.interrupted()) return kInterruptedExit;
  return success ? 0 : 1;
}

VIGIL_COMMAND("place", "place and time stationary agents on a graph (seed Chapter 4)", &RunPlace);

}  // namespace
}  // namespace vigil::cmd
