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
  std::size_t slot;  ///< index of loc among the locations any walked configuration covers
  double miss, false_alarm, deadline;
};

/// The combined sensors of a placement whose covered locations are `covered`
/// (PlacementEvaluator::Covered): one per location, with its error rates.
std::vector<Sensor> SensorsOf(const PlacementEvaluator& ev,
                              const std::vector<std::pair<int, std::uint32_t>>& covered,
                              const std::vector<double>& recurrence) {
  std::vector<Sensor> sensors;
  for (const auto& [loc, mask] : covered) {
    const ErrorRates e = ev.Errors(loc, mask);
    sensors.push_back({loc, 0, e.miss, e.false_alarm, recurrence[static_cast<std::size_t>(loc)]});
  }
  return sensors;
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
  // The out-edges of each node in the order of graph.edges (the order the draw accumulates in),
  // with their cumulative probabilities: the step below takes the first whose cumulative
  // probability exceeds the uniform, the last when none does (a sum that rounds below one).
  struct Out {
    double cum, dt;
    int loc, to;
  };
  std::vector<std::vector<Out>> out(static_cast<std::size_t>(n));
  for (const GraphEdge& e : graph.edges) {
    auto& o = out[static_cast<std::size_t>(e.from)];
    const double cum = (o.empty() ? 0.0 : o.back().cum) + e.probability;
    o.push_back({cum, e.length / graph.speed,
                 n + edge_index[static_cast<std::size_t>(e.from * n + e.to)], e.to});
  }
  const GraphEdge& front = graph.edges.front();  // every node has an out-edge (Validate)
  const Out none{0.0, front.length / graph.speed,
                 n + edge_index[static_cast<std::size_t>(front.from * n + front.to)], front.to};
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
    const auto& o = out[static_cast<std::size_t>(cur)];
    // The first edge with u < cum, found without a data-dependent branch (u is random: a
    // branch on it is mispredicted about every other step).
    std::size_t pick = o.size() - 1;
    for (std::size_t j = o.size(); j-- > 0;) pick = u < o[j].cum ? j : pick;
    const Out& e = o.empty() ? none : o[pick];
    edge_loc[s] = e.loc;
    edge_mid[s] = t + e.dt / 2.0;
    t += e.dt;
    cur = e.to;
  }
  return w;
}

/// Walks every configuration of `configs` over the same roaming object at once: the shared
/// uniform of each (step, location) is drawn once per step for all of them, and each
/// configuration still takes its sensors in its own order (its sums are those of a walk alone).
std::vector<WalkMetrics> WalkConfigurations(std::vector<std::vector<Sensor>> configs,
                                            const RoamingWalk& walk, std::uint64_t key) {
  std::vector<int> locs;
  for (const auto& c : configs)
    for (const Sensor& q : c) locs.push_back(q.loc);
  std::sort(locs.begin(), locs.end());
  locs.erase(std::unique(locs.begin(), locs.end()), locs.end());
  for (auto& c : configs)
    for (Sensor& q : c)
      q.slot = static_cast<std::size_t>(std::lower_bound(locs.begin(), locs.end(), q.loc) -
                                        locs.begin());
  // The counts go straight into each configuration's metrics; the ages are summed beside them.
  std::vector<WalkMetrics> out(configs.size());
  std::vector<double> age(configs.size(), 0.0);
  std::vector<double> u(locs.size());
  for (std::size_t s = 0; s < walk.edge_loc.size(); ++s) {
    const int node = walk.path[s], edge = walk.edge_loc[s];
    for (std::size_t i = 0; i < locs.size(); ++i)
      u[i] = SharedUniform(key, s, static_cast<std::uint64_t>(locs[i]));
    for (std::size_t c = 0; c < configs.size(); ++c) {
      WalkMetrics& w = out[c];
      for (const Sensor& q : configs[c]) {
        if (q.loc == node || q.loc == edge) {
          ++w.passages;
          if (u[q.slot] < q.miss) {
            ++w.misses;
          } else {
            // Detected at this time; the detection waits for the agent's next revisit, which
            // falls on the multiples of its deadline r = b (4.56).
            const double t = q.loc == node ? walk.node_time[s] : walk.edge_mid[s];
            age[c] += q.deadline * std::ceil(t / q.deadline) - t;
            ++w.detections;
          }
        } else {
          ++w.absent;
          if (u[q.slot] >= 1.0 - q.false_alarm) ++w.false_alarms;
        }
      }
    }
  }
  for (std::size_t c = 0; c < configs.size(); ++c) {
    WalkMetrics& w = out[c];
    w.false_alarm_rate =
        w.absent ? static_cast<double>(w.false_alarms) / static_cast<double>(w.absent) : 0.0;
    w.miss_rate =
        w.passages ? static_cast<double>(w.misses) / static_cast<double>(w.passages) : 0.0;
    w.mean_age = w.detections ? age[c] / static_cast<double>(w.detections) : 0.0;
  }
  return out;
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
  const std::vector<double> recurrence = LocationRecurrenceTimes(problem.graph);
  const std::uint64_t key = DeriveSeed(seed, run) ^ 0x5bd1e9955bd1e995ULL;
  // A walk depends on the placement only through its covered locations and their agent sets
  // (the three evaluators share every datum but the objective): equal sets, equal metrics.
  std::array<std::vector<std::pair<int, std::uint32_t>>, 3> covered;
  std::array<std::size_t, 3> same{};  // the first scheme with the same covered set
  std::vector<std::vector<Sensor>> configs;
  std::array<std::size_t, 3> config_of{};
  for (std::size_t s = 0; s < 3; ++s) {
    covered[s] = ev[s]->Covered(out.placement[s]);
    same[s] = s;
    for (std::size_t e = 0; e < s && same[s] == s; ++e)
      if (covered[e] == covered[s]) same[s] = e;
    if (same[s] == s) {
      config_of[s] = configs.size();
      configs.push_back(SensorsOf(*ev[s], covered[s], recurrence));
    } else {
      config_of[s] = config_of[same[s]];
    }
  }
  const std::vector<WalkMetrics> metrics = WalkConfigurations(std::move(configs), walk, key);
  for (std::size_t s = 0; s < 3; ++s) out.walk[s] = metrics[config_of[s]];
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
  const auto recurrence = LocationRecurrenceTimes(ev.problem().graph);
  return WalkConfigurations({SensorsOf(ev, ev.Covered(placement), recurrence)}, walk,
                            DeriveSeed(seed, 1) ^ 0x5bd1e9955bd1e995ULL)
      .front();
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
