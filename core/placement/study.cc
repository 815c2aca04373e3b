#include "core/placement/study.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>

#include "core/placement/solver.h"

namespace vigil::placement {
namespace {

/// Uniform in (0, hi]: the seed's U(0, hi) without the zero a variance or length cannot take.
double PositiveUniform(Rng& rng, double hi) { return hi * (1.0 - Uniform01(rng)); }

/// Counter-based uniform in [0, 1) for (key, step, location): the walks of the three
/// configurations share these numbers (common random numbers), so two configurations that
/// cover a location with the same combined sensor classify every passage there identically.
double SharedUniform(std::uint64_t key, std::uint64_t step, std::uint64_t loc) {
  return static_cast<double>(Mix64(key ^ Mix64((step << 16) ^ loc)) >> 11) * 0x1.0p-53;
}

bool Equal(double a, double b) {
  return std::abs(a - b) <= 1e-12 * std::max({1.0, std::abs(a), std::abs(b)});
}

struct Sensor {
  int loc;
  double miss, false_alarm, deadline;
};

WalkMetrics Walk(const PlacementEvaluator& ev, const std::vector<int>& placement,
                 const std::vector<int>& path, const std::vector<double>& node_time,
                 const std::vector<double>& edge_mid_time, const std::vector<int>& edge_loc,
                 const std::vector<double>& recurrence, std::uint64_t key) {
  std::vector<Sensor> sensors;
  for (const auto& [loc, mask] : ev.Covered(placement)) {
    const ErrorRates e = ev.Errors(loc, mask);
    sensors.push_back({loc, e.miss, e.false_alarm, recurrence[static_cast<std::size_t>(loc)]});
  }
  std::uint64_t absent = 0, alarms = 0, passages = 0, misses = 0, detections = 0;
  double age = 0.0;
  for (std::size_t s = 0; s < edge_loc.size(); ++s) {
    const int node = path[s], edge = edge_loc[s];
    for (const Sensor& q : sensors) {
      const double u = SharedUniform(key, s, static_cast<std::uint64_t>(q.loc));
      if (q.loc == node || q.loc == edge) {
        ++passages;
        if (u < q.miss) {
          ++misses;
        } else {
          // Detected at this time; the detection waits for the agent's next revisit, which falls
          // on the multiples of its deadline r = b (4.56).
          const double t = q.loc == node ? node_time[s] : edge_mid_time[s];
          age += q.deadline * std::ceil(t / q.deadline) - t;
          ++detections;
        }
      } else {
        ++absent;
        if (u >= 1.0 - q.false_alarm) ++alarms;
      }
    }
  }
  WalkMetrics w;
  w.absent = absent, w.false_alarms = alarms, w.passages = passages, w.misses = misses;
  w.detections = detections;
  w.false_alarm_rate = absent ? static_cast<double>(alarms) / static_cast<double>(absent) : 0.0;
  w.miss_rate = passages ? static_cast<double>(misses) / static_cast<double>(passages) : 0.0;
  w.mean_age = detections ? age / static_cast<double>(detections) : 0.0;
  return w;
}

/// The roaming object of §4.6.2: starts at a node drawn from pi and moves along the edges by the
/// chain at the graph's speed; step s is at node path[s] at node_time[s], then on edge location
/// edge_loc[s] (its midpoint at edge_mid[s]).
struct RoamingWalk {
  std::vector<int> path, edge_loc;
  std::vector<double> node_time, edge_mid;
};

RoamingWalk RoamingObject(const MarkovGraph& graph, const Eigen::VectorXd& pi, std::size_t steps,
                          Rng& rng) {
  const int n = graph.num_nodes;
  std::vector<int> edge_index(static_cast<std::size_t>(n * n), -1);
  for (std::size_t k = 0; k < graph.edges.size(); ++k)
    edge_index[static_cast<std::size_t>(graph.edges[k].from * n + graph.edges[k].to)] =
        static_cast<int>(k);
  // The out-edges of each node in the order of graph.edges (the order the draw accumulates in).
  std::vector<std::vector<std::size_t>> out_edges(static_cast<std::size_t>(n));
  for (std::size_t k = 0; k < graph.edges.size(); ++k)
    out_edges[static_cast<std::size_t>(graph.edges[k].from)].push_back(k);
  RoamingWalk w;
  auto& path = w.path;
  auto& edge_loc = w.edge_loc;
  auto& node_time = w.node_time;
  auto& edge_mid = w.edge_mid;
  path.resize(steps + 1), edge_loc.resize(steps);
  node_time.resize(steps + 1), edge_mid.resize(steps);
  double u = Uniform01(rng), acc = 0.0;
  int cur = n - 1;
  for (int i = 0; i < n; ++i) {
    acc += pi(i);
    if (u < acc) {
      cur = i;
      break;
    }
  }
  double t = 0.0;
  for (std::size_t s = 0; s < steps; ++s) {
    path[s] = cur;
    node_time[s] = t;
    u = Uniform01(rng);
    acc = 0.0;
    const GraphEdge* chosen = &graph.edges.front();  // replaced: every node has an out-edge
    for (const std::size_t k : out_edges[static_cast<std::size_t>(cur)]) {
      const GraphEdge& e = graph.edges[k];
      chosen = &e;
      acc += e.probability;
      if (u < acc) break;
    }
    const int k = edge_index[static_cast<std::size_t>(chosen->from * n + chosen->to)];
    edge_loc[s] = n + k;
    const double dt = chosen->length / graph.speed;
    edge_mid[s] = t + dt / 2.0;
    t += dt;
    cur = chosen->to;
  }
  return w;
}

}  // namespace

Relation Compare(const std::vector<int>& a, const std::vector<int>& b) {
  if (a == b) return Relation::kIdentical;
  const std::set<int> sa(a.begin(), a.end()), sb(b.begin(), b.end());
  return sa == sb ? Relation::kSimilar : Relation::kDistinct;
}

Winner MinimumOf(const std::array<double, 3>& v) {
  if (Equal(v[0], v[1]) && Equal(v[1], v[2])) return Winner::kAllEqual;
  for (int i = 0; i < 3; ++i) {
    bool strict = true;
    for (int j = 0; j < 3; ++j)
      if (j != i && !(v[static_cast<std::size_t>(i)] < v[static_cast<std::size_t>(j)] &&
                      !Equal(v[static_cast<std::size_t>(i)], v[static_cast<std::size_t>(j)])))
        strict = false;
    if (strict) return static_cast<Winner>(i);
  }
  return Winner::kOther;
}

PlacementProblem RandomStudyProblem(const StudyConfig& config, Rng& rng) {
  PlacementProblem p;
  const int n = config.nodes;
  p.graph.num_nodes = n;
  std::vector<double> len(static_cast<std::size_t>(n * n), 0.0);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      len[static_cast<std::size_t>(i * n + j)] = len[static_cast<std::size_t>(j * n + i)] =
          PositiveUniform(rng, 15.0);
  for (int i = 0; i < n; ++i) {
    std::vector<double> row;
    double sum = 0.0;
    for (int j = 0; j < n; ++j) {
      if (j == i) continue;
      row.push_back(PositiveUniform(rng, 1.0));
      sum += row.back();
    }
    for (int j = 0, k = 0; j < n; ++j) {
      if (j == i) continue;
      p.graph.edges.push_back({i, j, row[static_cast<std::size_t>(k++)] / sum,
                               len[static_cast<std::size_t>(i * n + j)]});
    }
  }
  for (int j = 0; j < config.agents; ++j) p.variances.push_back(PositiveUniform(rng, 100.0));
  p.object_mean = PositiveUniform(rng, 100.0);
  p.object_variance = PositiveUniform(rng, 100.0);
  p.estimator = config.estimator;
  return p;
}

StudyRun RunStudyInstance(const StudyConfig& config, std::uint64_t seed, std::uint64_t run) {
  Rng rng = MakeRng(seed, run);
  PlacementProblem problem = RandomStudyProblem(config, rng);
  StudyRun out;
  std::array<std::unique_ptr<PlacementEvaluator>, 3> ev;
  const Objective objectives[3] = {Objective::kFisher, Objective::kMisclassification,
                                   Objective::kPenalty};
  for (std::size_t s = 0; s < 3; ++s) {
    problem.objective = objectives[s];
    ev[s] = std::make_unique<PlacementEvaluator>(problem);
    out.placement[s] = Solve(*ev[s], {.max_ties_listed = 1}).assignment;
  }
  out.pair = {Compare(out.placement[0], out.placement[1]),
              Compare(out.placement[0], out.placement[2]),
              Compare(out.placement[1], out.placement[2])};
  if (out.pair[0] == Relation::kIdentical && out.pair[1] == Relation::kIdentical) {
    out.all = Relation::kIdentical;
  } else if (out.pair[0] != Relation::kDistinct && out.pair[1] != Relation::kDistinct) {
    out.all = Relation::kSimilar;
  } else {
    out.all = Relation::kDistinct;
  }
  if (config.walk_steps <= 0) return out;

  const RoamingWalk walk = RoamingObject(problem.graph, ev[0]->stationary(),
                                         static_cast<std::size_t>(config.walk_steps), rng);
  const auto& path = walk.path;
  const auto& node_time = walk.node_time;
  const auto& edge_mid = walk.edge_mid;
  const auto& edge_loc = walk.edge_loc;
  const auto& graph = problem.graph;
  const std::vector<double> recurrence = LocationRecurrenceTimes(graph);
  const std::uint64_t key = DeriveSeed(seed, run) ^ 0x5bd1e9955bd1e995ULL;
  // A walk depends on the placement only through its covered locations and their agent sets
  // (the three evaluators share every datum but the objective): equal sets, equal metrics.
  std::array<std::vector<std::pair<int, std::uint32_t>>, 3> covered;
  for (std::size_t s = 0; s < 3; ++s) {
    covered[s] = ev[s]->Covered(out.placement[s]);
    std::size_t same = s;
    for (std::size_t e = 0; e < s && same == s; ++e)
      if (covered[e] == covered[s]) same = e;
    out.walk[s] = same < s ? out.walk[same]
                           : Walk(*ev[s], out.placement[s], path, node_time, edge_mid, edge_loc,
                                  recurrence, key);
  }
  out.winner = {MinimumOf({out.walk[0].false_alarm_rate, out.walk[1].false_alarm_rate,
                           out.walk[2].false_alarm_rate}),
                MinimumOf({out.walk[0].miss_rate, out.walk[1].miss_rate, out.walk[2].miss_rate}),
                MinimumOf({out.walk[0].mean_age, out.walk[1].mean_age, out.walk[2].mean_age})};
  return out;
}

WalkMetrics WalkPlacement(const PlacementEvaluator& ev, const std::vector<int>& placement,
                          int steps, std::uint64_t seed) {
  Rng rng = MakeRng(seed, 0);
  const RoamingWalk walk =
      RoamingObject(ev.problem().graph, ev.stationary(), static_cast<std::size_t>(steps), rng);
  return Walk(ev, placement, walk.path, walk.node_time, walk.edge_mid, walk.edge_loc,
              LocationRecurrenceTimes(ev.problem().graph),
              DeriveSeed(seed, 1) ^ 0x5bd1e9955bd1e995ULL);
}

void StudyTally::Add(const StudyRun& r) {
  ++runs;
  ++all[static_cast<std::size_t>(r.all)];
  for (std::size_t k = 0; k < 3; ++k) ++pair[k][static_cast<std::size_t>(r.pair[k])];
  for (std::size_t k = 0; k < 3; ++k) ++winner[k][static_cast<std::size_t>(r.winner[k])];
}

void StudyTally::Merge(const StudyTally& o) {
  runs += o.runs;
  for (std::size_t i = 0; i < 3; ++i) {
    all[i] += o.all[i];
    for (std::size_t j = 0; j < 3; ++j) pair[i][j] += o.pair[i][j];
    for (std::size_t j = 0; j < 5; ++j) winner[i][j] += o.winner[i][j];
  }
}

Proportion ProportionOf(std::uint64_t count, std::uint64_t total) {
  if (total == 0) return {};
  const double p = static_cast<double>(count) / static_cast<double>(total);
  return {p, 1.96 * std::sqrt(p * (1.0 - p) / static_cast<double>(total))};
}

}  // namespace vigil::placement
