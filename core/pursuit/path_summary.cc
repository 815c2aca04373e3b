#include "core/pursuit/path_summary.h"

#include <algorithm>
#include <numeric>

namespace vigil::pursuit {

PathSummary SummarizePaths(const PathSet& set, std::size_t k, int node_count) {
  PathSummary s;
  s.generated = true;
  s.origin_time = set.origin_time;
  s.path_count = set.paths.size();
  s.truncated = set.truncated;
  if (!set.paths.empty() && !set.paths.front().nodes.empty())
    s.origin_node = set.paths.front().nodes.front();
  s.node_mass.assign(static_cast<std::size_t>(std::max(0, node_count)), 0.0);

  // Per-node mass: each path once per node it passes (`seen` holds the last path that counted).
  std::vector<std::size_t> seen(s.node_mass.size(), set.paths.size());
  for (std::size_t i = 0; i < set.paths.size(); ++i) {
    const IntruderPath& p = set.paths[i];
    for (const int n : p.nodes) {
      if (n < 0 || static_cast<std::size_t>(n) >= s.node_mass.size()) continue;
      const auto u = static_cast<std::size_t>(n);
      if (seen[u] == i) continue;
      seen[u] = i;
      s.node_mass[u] += p.probability;
    }
  }

  // The k most probable, in a total order that depends on the set's contents only.
  std::vector<std::size_t> order(set.paths.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  const auto before = [&set](std::size_t a, std::size_t b) {
    const IntruderPath& pa = set.paths[a];
    const IntruderPath& pb = set.paths[b];
    if (pa.probability != pb.probability) return pa.probability > pb.probability;
    if (pa.nodes != pb.nodes) return pa.nodes < pb.nodes;
    return a < b;
  };
  const std::size_t kept = std::min(k, order.size());
  std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(kept), order.end(),
                    before);
  for (std::size_t i = 0; i < kept; ++i) {
    const IntruderPath& p = set.paths[order[i]];
    s.top.push_back({p.nodes, p.probability});
  }
  return s;
}

}  // namespace vigil::pursuit
