#include "core/pursuit/road_network.h"

#include <algorithm>
#include <limits>
#include <queue>

namespace vigil::pursuit {

RoadNetwork::RoadNetwork(std::vector<Point2> positions, int junctions)
    : positions_(std::move(positions)),
      base_(static_cast<int>(positions_.size()) - 1 - junctions),
      arcs_(positions_.size()) {
  flight_ = DistanceMatrix(positions_);
  Finalize();
}

void RoadNetwork::AddRoad(int a, int b, double length, bool one_way) {
  if (length <= 0.0) length = flight_(a, b);
  auto add = [&](int from, int to) {
    auto& arcs = arcs_[static_cast<std::size_t>(from)];
    for (auto& arc : arcs) {
      if (arc.to == to) {
        arc.length = length;
        return;
      }
    }
    arcs.push_back({to, length});
    std::sort(arcs.begin(), arcs.end(),
              [](const RoadArc& x, const RoadArc& y) { return x.to < y.to; });
  };
  add(a, b);
  if (!one_way) add(b, a);
}

double RoadNetwork::RoadLength(int a, int b) const {
  for (const auto& arc : Arcs(a)) {
    if (arc.to == b) return arc.length;
  }
  return -1.0;
}

double RoadNetwork::MeanRoadLength() const {
  double sum = 0.0;
  int count = 0;
  for (const auto& arcs : arcs_) {
    for (const auto& arc : arcs) {
      sum += arc.length;
      ++count;
    }
  }
  return count > 0 ? sum / count : 0.0;
}

void RoadNetwork::Finalize() {
  const int n = node_count();
  const double inf = std::numeric_limits<double>::infinity();
  road_dist_ = Eigen::MatrixXd::Constant(n, n, inf);
  for (int s = 0; s < n; ++s) {
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    road_dist_(s, s) = 0.0;
    queue.push({0.0, s});
    while (!queue.empty()) {
      auto [d, u] = queue.top();
      queue.pop();
      if (d > road_dist_(s, u)) continue;
      for (const auto& arc : Arcs(u)) {
        if (d + arc.length < road_dist_(s, arc.to)) {
          road_dist_(s, arc.to) = d + arc.length;
          queue.push({road_dist_(s, arc.to), arc.to});
        }
      }
    }
  }
}

Validation RoadNetwork::Validate() const {
  for (int i = 0; i < node_count(); ++i) {
    for (const auto& arc : Arcs(i)) {
      if (!(arc.length > 0.0)) {
        return FieldError{"roads", "roads of positive length",
                          "a zero-length road between nodes at one position"};
      }
    }
  }
  for (int i = 0; i < node_count(); ++i) {
    if (IsBase(i)) continue;
    const std::string who = IsJunction(i) ? "junction " + std::to_string(i - base_ - 1)
                                          : "stationary[" + std::to_string(i) + "]";
    if (Arcs(i).empty()) {
      return FieldError{"roads", "at least one road leaving every stationary agent and junction",
                        "none from " + who};
    }
    if (!(road_dist_(i, base()) < std::numeric_limits<double>::infinity())) {
      return FieldError{"roads", "a road path from every stationary agent and junction to the base",
                        "none from " + who};
    }
  }
  return std::nullopt;
}

std::vector<std::pair<int, int>> GabrielGraph(const std::vector<Point2>& points) {
  std::vector<std::pair<int, int>> edges;
  const int n = static_cast<int>(points.size());
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const Point2 mid =
          0.5 * (points[static_cast<std::size_t>(i)] + points[static_cast<std::size_t>(j)]);
      const double r2 =
          0.25 *
          (points[static_cast<std::size_t>(i)] - points[static_cast<std::size_t>(j)]).squaredNorm();
      bool empty = true;
      for (int k = 0; k < n && empty; ++k) {
        if (k == i || k == j) continue;
        if ((points[static_cast<std::size_t>(k)] - mid).squaredNorm() <= r2) empty = false;
      }
      if (empty) edges.emplace_back(i, j);
    }
  }
  return edges;
}

}  // namespace vigil::pursuit
