#include "core/pursuit/intruder_paths.h"

#include <algorithm>
#include <bit>
#include <limits>

namespace vigil::pursuit {

double PathSet::Mass() const {
  double m = 0.0;
  for (const auto& p : paths) m += p.probability;
  return m;
}

namespace {

struct Generator {
  const RoadNetwork& roads;
  const IntruderModel& model;
  const std::vector<EmptyQuery>* queries;
  double t_f;
  const PathOptions& options;
  const StopCondition& stop;
  PathSet* out;
  bool halt = false;

  bool Ruled(int node, double t_max) const {
    if (queries == nullptr) return false;
    for (const auto& q : *queries) {
      if (q.node == node && t_max <= q.time) return true;
    }
    return false;
  }

  // Depth-first expansion of `path` whose last node is reached in [t_min, t_max].
  void Expand(IntruderPath& path, double t_min, double t_max) {
    const int last = path.nodes.back();
    const auto& arcs = roads.Arcs(last);
    const auto& row = model.TransitionRow(last);
    const double v_min = model.speed().MinSpeed();
    const double v_max = model.speed().MaxSpeed();
    if (roads.IsBase(last) || arcs.empty() || halt) {
      out->paths.push_back(path);
      return;
    }
    if (path.nodes.size() > options.max_roads) {
      out->truncated = true;  // this path only
      out->paths.push_back(path);
      return;
    }
    if (out->paths.size() >= options.max_paths || stop.Charge()) {
      out->truncated = halt = true;  // every open branch is admitted as it is
      out->paths.push_back(path);
      return;
    }
    const double p = path.probability;
    for (std::size_t a = 0; a < arcs.size(); ++a) {
      if (!(row[a] > 0.0)) continue;
      const RoadArc& arc = arcs[a];
      const double next_max =
          v_min > 0.0 ? t_max + arc.length / v_min : std::numeric_limits<double>::infinity();
      if (Ruled(arc.to, next_max)) continue;
      const double next_min = t_min + arc.length / v_max;
      path.nodes.push_back(arc.to);
      path.distance.push_back(path.distance.back() + arc.length);
      path.probability = p * row[a];
      if (next_min >= t_f || roads.IsBase(arc.to)) {
        out->paths.push_back(path);
      } else {
        Expand(path, next_min, next_max);
      }
      path.nodes.pop_back();
      path.distance.pop_back();
    }
    path.probability = p;
  }
};

}  // namespace

PathSet GeneratePaths(const RoadNetwork& roads, const IntruderModel& model,
                      const Detection& detection, const std::vector<EmptyQuery>& empty_queries,
                      double t_f, const PathOptions& options, const StopCondition& stop) {
  PathSet set;
  set.origin_time = detection.time;
  if (detection.node < 0) return set;
  auto run = [&](const std::vector<EmptyQuery>* queries) {
    set.paths.clear();
    set.truncated = false;
    Generator g{roads, model, queries, t_f, options, stop, &set};
    IntruderPath start;
    start.nodes = {detection.node};
    start.distance = {0.0};
    start.probability = 1.0;
    g.Expand(start, detection.time, detection.time);
  };
  run(&empty_queries);
  double mass = set.Mass();
  if (!(mass > 0.0)) {
    // The queries contradict every branch the model allows within the credible speed band (the
    // intruder was faster or slower than mu +/- k sigma): fall back to the model alone.
    run(nullptr);
    set.empty_queries_ignored = true;
    mass = set.Mass();
  }
  if (mass > 0.0) {
    for (auto& p : set.paths) p.probability /= mass;
  }
  return set;
}

InterceptionModel::InterceptionModel(const PathSet& paths, const SpeedDistribution& speed,
                                     int node_count)
    : origin_(paths.origin_time),
      speed_(speed),
      by_node_(static_cast<std::size_t>(node_count)),
      repeats_(static_cast<std::size_t>(node_count), 0) {
  struct Occurrence {
    int path;
    double distance;
  };
  std::vector<std::vector<Occurrence>> occ(static_cast<std::size_t>(node_count));
  for (std::size_t a = 0; a < paths.paths.size(); ++a) {
    const auto& p = paths.paths[a];
    path_probability_.push_back(p.probability);
    for (std::size_t b = 1; b < p.nodes.size(); ++b) {
      const auto node = static_cast<std::size_t>(p.nodes[b]);
      if (!occ[node].empty() && occ[node].back().path == static_cast<int>(a)) repeats_[node] = 1;
      occ[node].push_back({static_cast<int>(a), p.distance[b]});
    }
  }
  // One group per distinct distance, its paths in increasing index (the order occurrences were
  // listed in), its mass summed in that order; then the groups in increasing distance.
  // Open addressing on the distance's bits (distances are > 0 and finite, so equal bits are
  // equal values): slot -> group index + 1, 0 = empty.
  std::vector<std::uint32_t> slots;
  for (std::size_t node = 0; node < occ.size(); ++node) {
    auto& groups = by_node_[node];
    std::size_t capacity = 16;
    while (capacity < 2 * occ[node].size()) capacity *= 2;
    slots.assign(capacity, 0);
    for (const auto& e : occ[node]) {
      const auto bits = std::bit_cast<std::uint64_t>(e.distance);
      std::size_t h = static_cast<std::size_t>((bits * 0x9e3779b97f4a7c15ULL) >> 20);
      for (;; ++h) {
        std::uint32_t& slot = slots[h & (capacity - 1)];
        if (slot == 0) {
          groups.push_back({e.distance, 0.0, {}});
          slot = static_cast<std::uint32_t>(groups.size());
          break;
        }
        if (groups[slot - 1].distance == e.distance) break;
      }
      Group& g = groups[slots[h & (capacity - 1)] - 1];
      g.mass += path_probability_[static_cast<std::size_t>(e.path)];
      g.paths.push_back(e.path);
    }
    std::sort(groups.begin(), groups.end(),
              [](const Group& x, const Group& y) { return x.distance < y.distance; });
  }
  // Speeds farther than 8 sigma from the mean carry < 1e-15 of the mass: intervals outside this
  // band are skipped and intervals are clipped to it (the result changes by less than 1e-14).
  band_lo_ = std::max(0.0, speed.mean() - 8.0 * speed.sd());
  band_hi_ = speed.mean() + 8.0 * speed.sd();
}

double InterceptionModel::PassProbability(int node, double t_i, double t_f) const {
  return CaptureProbability({node}, t_i, t_f);
}

double InterceptionModel::CaptureProbability(const std::vector<int>& loitered, double t_i,
                                             double t_f) const {
  if (path_probability_.empty() || loitered.empty()) return 0.0;
  const double ri = t_i - origin_;
  const double rf = t_f - origin_;
  if (!(rf > ri) || rf <= 0.0) return 0.0;
  const double inf = std::numeric_limits<double>::infinity();
  struct Hit {
    const Group* group;
    double lo, hi, p;
  };
  thread_local std::vector<Hit> hits;
  hits.clear();
  bool may_overlap = loitered.size() > 1;
  double simple = 0.0;  // sum over occurrences: exact when no path has two of them
  for (int node : loitered) {
    if (node < 0 || node >= static_cast<int>(by_node_.size())) continue;
    if (repeats_[static_cast<std::size_t>(node)]) may_overlap = true;
    // [D / rf, D / ri] meets [band_lo, band_hi] iff band_lo * ri <= D <= band_hi * rf.
    const auto& groups = by_node_[static_cast<std::size_t>(node)];
    const double d_min = band_lo_ * std::max(ri, 0.0);
    const double d_max = band_hi_ * rf;
    auto it = std::lower_bound(groups.begin(), groups.end(), d_min,
                               [](const Group& g, double d) { return g.distance < d; });
    for (; it != groups.end() && it->distance <= d_max; ++it) {
      const double lo = std::max(it->distance / rf, band_lo_);
      const double hi = std::min(ri > 0.0 ? it->distance / ri : inf, band_hi_);
      if (!(hi > lo)) continue;
      const double p = speed_.ProbabilityBetween(lo, hi);
      simple += it->mass * p;
      hits.push_back({&*it, lo, hi, p});
    }
  }
  if (!may_overlap || hits.size() < 2) return std::min(1.0, simple);
  // Paths with two or more occurrences: replace their summed terms by the probability of the
  // union of their speed intervals.
  struct Interval {
    int path;
    double lo, hi, p;
  };
  thread_local std::vector<Interval> all;
  thread_local std::vector<std::uint64_t> stamp;
  thread_local std::vector<int> count;
  thread_local std::uint64_t epoch = 0;
  all.clear();
  if (stamp.size() < path_probability_.size()) {
    stamp.resize(path_probability_.size(), 0);
    count.resize(path_probability_.size(), 0);
  }
  ++epoch;
  for (const auto& h : hits) {
    for (int path : h.group->paths) {
      const auto k = static_cast<std::size_t>(path);
      if (stamp[k] != epoch) {
        stamp[k] = epoch;
        count[k] = 0;
      }
      ++count[k];
    }
  }
  for (const auto& h : hits) {
    for (int path : h.group->paths) {
      if (count[static_cast<std::size_t>(path)] > 1) all.push_back({path, h.lo, h.hi, h.p});
    }
  }
  std::sort(all.begin(), all.end(), [](const Interval& a, const Interval& b) {
    return a.path != b.path ? a.path < b.path : a.lo < b.lo;
  });
  double total = simple;
  std::size_t i = 0;
  while (i < all.size()) {
    std::size_t j = i + 1;
    while (j < all.size() && all[j].path == all[i].path) ++j;
    if (j - i > 1) {
      double summed = 0.0, united = 0.0;
      double lo = all[i].lo, hi = all[i].hi;
      for (std::size_t k = i; k < j; ++k) {
        summed += all[k].p;
        if (k == i) continue;
        if (all[k].lo <= hi) {
          hi = std::max(hi, all[k].hi);
        } else {
          united += speed_.ProbabilityBetween(lo, hi);
          lo = all[k].lo;
          hi = all[k].hi;
        }
      }
      united += speed_.ProbabilityBetween(lo, hi);
      total += path_probability_[static_cast<std::size_t>(all[i].path)] *
               (std::min(1.0, united) - summed);
    }
    i = j;
  }
  return std::clamp(total, 0.0, 1.0);
}

std::size_t CaptureMemo::KeyHash::operator()(const Key& k) const {
  std::uint64_t h = k.t_i * 0x9e3779b97f4a7c15ULL ^ (k.t_f + 0x632be59bd9b4e019ULL) ^ k.count;
  for (int n : k.nodes) h = (h ^ static_cast<std::uint64_t>(n + 1)) * 0x100000001b3ULL;
  return static_cast<std::size_t>(h ^ (h >> 29));
}

void CaptureMemo::Reset(const InterceptionModel* model) {
  model_ = model;
  answers_.clear();
}

double CaptureMemo::CaptureProbability(const std::vector<int>& loitered, double t_i, double t_f) {
  if (model_ == nullptr) return 0.0;
  if (model_->empty() || loitered.empty() || loitered.size() > kMaxNodes)
    return model_->CaptureProbability(loitered, t_i, t_f);
  Key key;
  key.t_i = std::bit_cast<std::uint64_t>(t_i);
  key.t_f = std::bit_cast<std::uint64_t>(t_f);
  key.count = loitered.size();
  std::copy(loitered.begin(), loitered.end(), key.nodes.begin());
  const auto it = answers_.find(key);
  if (it != answers_.end()) return it->second;
  const double p = model_->CaptureProbability(loitered, t_i, t_f);
  answers_.emplace(key, p);
  return p;
}

}  // namespace vigil::pursuit
