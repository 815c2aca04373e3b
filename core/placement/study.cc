#include "core/placement/study.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>
#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "core/placement/solver.h"

namespace vigil::placement {
namespace {

/// Uniform in (0, hi]: the seed's U(0, hi) without the zero a variance or length cannot take.
double PositiveUniform(Rng& rng, double hi) { return hi * (1.0 - Uniform01(rng)); }

/// The walks' shared uniforms: for (key, step, location) the counter-based uniform h 2^-53 in
/// [0, 1), h = Mix64(key ^ Mix64((step << 16) ^ location)) >> 11 (53 bits). The walks of the
/// three configurations share these numbers (common random numbers), so two configurations that
/// cover a location with the same combined sensor classify every passage there identically.
///
/// InnerColumn gives the key-independent half, Mix64((s << 16) ^ loc) for s < steps. It is the
/// same in every run of a study, so each thread keeps the columns it has made (walks of up to
/// 4096 steps; longer ones are made each time in `scratch`).
const std::uint64_t* InnerColumn(std::uint64_t loc, std::size_t steps,
                                 std::vector<std::uint64_t>& scratch) {
  thread_local std::vector<std::vector<std::uint64_t>> cache;
  std::vector<std::uint64_t>* column = &scratch;
  if (steps <= 4096) {
    if (cache.size() <= loc) cache.resize(loc + 1);
    column = &cache[loc];
    if (column->size() == steps) return column->data();
  }
  column->resize(steps);
  for (std::size_t s = 0; s < steps; ++s) (*column)[s] = Mix64((s << 16) ^ loc);
  return column->data();
}

/// column[s] = Mix64(key ^ inner[s]) >> 11, the shared uniform h of (key, s, loc), from
/// InnerColumn(loc): the walk's largest cost. Where the CPU has AVX2, four steps at a time (the
/// 64-bit products from 32-bit ones: the same integers, so the same walk).
void FillUniformColumn(std::uint64_t* column, const std::uint64_t* inner, std::size_t steps,
                       std::uint64_t key);

#if defined(__x86_64__)
__attribute__((target("avx2"))) __m256i Mul64(__m256i a, std::uint64_t c) {
  const __m256i lo = _mm256_set1_epi64x(static_cast<long long>(c & 0xffffffffULL));
  const __m256i hi = _mm256_set1_epi64x(static_cast<long long>(c >> 32));
  const __m256i cross =
      _mm256_add_epi64(_mm256_mul_epu32(_mm256_srli_epi64(a, 32), lo), _mm256_mul_epu32(a, hi));
  return _mm256_add_epi64(_mm256_mul_epu32(a, lo), _mm256_slli_epi64(cross, 32));
}

/// Mix64 (core/common/rng.h) of four lanes.
__attribute__((target("avx2"))) __m256i Mix64x4(__m256i z) {
  z = _mm256_add_epi64(z, _mm256_set1_epi64x(static_cast<long long>(0x9e3779b97f4a7c15ULL)));
  z = Mul64(_mm256_xor_si256(z, _mm256_srli_epi64(z, 30)), 0xbf58476d1ce4e5b9ULL);
  z = Mul64(_mm256_xor_si256(z, _mm256_srli_epi64(z, 27)), 0x94d049bb133111ebULL);
  return _mm256_xor_si256(z, _mm256_srli_epi64(z, 31));
}

__attribute__((target("avx2"))) std::size_t FillUniformColumnAvx2(std::uint64_t* column,
                                                                  const std::uint64_t* inner,
                                                                  std::size_t steps,
                                                                  std::uint64_t key) {
  const __m256i k = _mm256_set1_epi64x(static_cast<long long>(key));
  std::size_t s = 0;
  for (; s + 4 <= steps; s += 4) {
    const __m256i in = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(inner + s));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(column + s),
                        _mm256_srli_epi64(Mix64x4(_mm256_xor_si256(k, in)), 11));
  }
  return s;
}
#endif

void FillUniformColumn(std::uint64_t* column, const std::uint64_t* inner, std::size_t steps,
                       std::uint64_t key) {
  std::size_t s = 0;
#if defined(__x86_64__)
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2) s = FillUniformColumnAvx2(column, inner, steps, key);
#endif
  for (; s < steps; ++s) column[s] = Mix64(key ^ inner[s]) >> 11;
}

/// The smallest h with h 2^-53 >= p, for p in [0, 1]: a uniform h 2^-53 is < p exactly when h is
/// below it (p 2^53 is exact), so the walk compares integers.
std::uint64_t UniformBitsFrom(double p) {
  return static_cast<std::uint64_t>(std::ceil(std::ldexp(p, 53)));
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
  // One flat table, node i's out-edges at [first[i], first[i + 1]): the walk below is a chain of
  // dependent loads (node -> its edges -> the next node), so it keeps that chain short.
  std::vector<std::size_t> first(static_cast<std::size_t>(n) + 1, 0);
  for (const GraphEdge& e : graph.edges) ++first[static_cast<std::size_t>(e.from) + 1];
  for (int i = 0; i < n; ++i)
    first[static_cast<std::size_t>(i) + 1] += first[static_cast<std::size_t>(i)];
  std::vector<Out> out(graph.edges.size(), Out{0.0, 0.0, 0, 0});
  std::vector<std::size_t> fill(first.begin(), first.end() - 1);
  std::vector<double> cum(static_cast<std::size_t>(n), 0.0);
  for (const GraphEdge& e : graph.edges) {
    const auto from = static_cast<std::size_t>(e.from);
    cum[from] += e.probability;
    out[fill[from]++] = {cum[from], e.length / graph.speed,
                         n + edge_index[static_cast<std::size_t>(e.from * n + e.to)], e.to};
  }
  const GraphEdge& front = graph.edges.front();  // every node has an out-edge (Validate)
  const Out none{0.0, front.length / graph.speed,
                 n + edge_index[static_cast<std::size_t>(front.from * n + front.to)], front.to};
  RoamingWalk w;
  w.path.resize(steps + 1), w.edge_loc.resize(steps);
  w.node_time.resize(steps + 1), w.edge_mid.resize(steps);
  int* path = w.path.data();
  int* edge_loc = w.edge_loc.data();
  double* node_time = w.node_time.data();
  double* edge_mid = w.edge_mid.data();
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
    const std::size_t b = first[static_cast<std::size_t>(cur)],
                      e = first[static_cast<std::size_t>(cur) + 1];
    // The first edge with u < cum, found without a data-dependent branch (u is random: a
    // branch on it is mispredicted about every other step).
    std::size_t pick = e - 1;
    for (std::size_t j = e; j-- > b;) pick = u < out[j].cum ? j : pick;
    const Out& o = b == e ? none : out[pick];
    edge_loc[s] = o.loc;
    edge_mid[s] = t + o.dt / 2.0;
    t += o.dt;
    cur = o.to;
  }
  path[steps] = cur;
  node_time[steps] = t;
  return w;
}

/// Walks every configuration of `configs` over the same roaming object. What does not depend on
/// the configuration is computed once per covered location: the shared uniform of each step, the
/// steps the object is there and the age a detection there would have. Each sensor then counts
/// its false alarms over every step (a branch-free pass) less those of the steps the object was
/// there, and its misses and detections over those steps alone.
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
  const std::size_t steps = walk.edge_loc.size();
  // One column of steps per covered location.
  std::vector<std::uint64_t> u(locs.size() * steps);
  std::vector<std::uint64_t> scratch;
  for (std::size_t i = 0; i < locs.size(); ++i) {
    const auto loc = static_cast<std::uint64_t>(locs[i]);
    FillUniformColumn(u.data() + i * steps, InnerColumn(loc, steps, scratch), steps, key);
  }
  // The object's passages at each covered location: the step and its detection time.
  struct Passage {
    std::size_t step;
    double time;
  };
  std::vector<std::vector<Passage>> passages(locs.size());
  const int most = *std::max_element(walk.edge_loc.begin(), walk.edge_loc.end());
  std::vector<int> slot_of(static_cast<std::size_t>(std::max(most, locs.back())) + 1, -1);
  for (std::size_t i = 0; i < locs.size(); ++i)
    slot_of[static_cast<std::size_t>(locs[i])] = static_cast<int>(i);
  for (std::size_t s = 0; s < steps; ++s) {
    if (const int i = slot_of[static_cast<std::size_t>(walk.path[s])]; i >= 0)
      passages[static_cast<std::size_t>(i)].push_back({s, walk.node_time[s]});
    if (const int i = slot_of[static_cast<std::size_t>(walk.edge_loc[s])]; i >= 0)
      passages[static_cast<std::size_t>(i)].push_back({s, walk.edge_mid[s]});
  }
  std::vector<WalkMetrics> out(configs.size());
  for (std::size_t c = 0; c < configs.size(); ++c) {
    WalkMetrics& w = out[c];
    double age = 0.0;
    for (const Sensor& q : configs[c]) {
      // A false alarm is a uniform >= 1 - P(false alarm), a miss one < P(miss).
      const std::uint64_t* v = u.data() + q.slot * steps;
      const std::uint64_t alarm = UniformBitsFrom(1.0 - q.false_alarm);
      const std::uint64_t miss = UniformBitsFrom(q.miss);
      std::uint64_t alarms = 0;
      for (std::size_t s = 0; s < steps; ++s) alarms += v[s] >= alarm;
      double sensor_age = 0.0;
      for (const Passage& p : passages[q.slot]) {
        const std::uint64_t x = v[p.step];
        alarms -= x >= alarm;  // the object was there: not a false alarm
        if (x < miss) {
          ++w.misses;
        } else {
          // Detected at this time; the detection waits for the agent's next revisit, which
          // falls on the multiples of its deadline r = b (4.56).
          sensor_age += q.deadline * std::ceil(p.time / q.deadline) - p.time;
          ++w.detections;
        }
      }
      w.passages += passages[q.slot].size();
      w.absent += steps - passages[q.slot].size();
      w.false_alarms += alarms;
      age += sensor_age;
    }
    w.false_alarm_rate =
        w.absent ? static_cast<double>(w.false_alarms) / static_cast<double>(w.absent) : 0.0;
    w.miss_rate =
        w.passages ? static_cast<double>(w.misses) / static_cast<double>(w.passages) : 0.0;
    w.mean_age = w.detections ? age / static_cast<double>(w.detections) : 0.0;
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
    // One model for the three objectives: each evaluator copies the previous one's.
    problem.objective = objectives[s];
    ev[s] = s == 0 ? std::make_unique<PlacementEvaluator>(problem)
                   : std::make_unique<PlacementEvaluator>(*ev[s - 1], objectives[s]);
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
