#include "core/placement/markov_chain.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <numbers>
#include <unordered_set>

namespace vigil::placement {
namespace {

constexpr double kRowSumTolerance = 1e-6;

std::string NodeField(int i) { return FieldPath("nodes", static_cast<std::size_t>(i), ""); }
std::string EdgeField(std::size_t k, const std::string& member) {
  return FieldPath("edges", k, member);
}

/// Nodes reachable from node 0 following edges forwards (or backwards when `reverse`).
std::vector<bool> Reachable(const MarkovGraph& g, bool reverse) {
  std::vector<std::vector<int>> adj(static_cast<std::size_t>(g.num_nodes));
  for (const auto& e : g.edges)
    adj[static_cast<std::size_t>(reverse ? e.to : e.from)].push_back(reverse ? e.from : e.to);
  std::vector<bool> seen(static_cast<std::size_t>(g.num_nodes), false);
  std::vector<int> stack{0};
  seen[0] = true;
  while (!stack.empty()) {
    const int u = stack.back();
    stack.pop_back();
    for (int b : adj[static_cast<std::size_t>(u)]) {
      if (!seen[static_cast<std::size_t>(b)]) {
        seen[static_cast<std::size_t>(b)] = true;
        stack.push_back(b);
      }
    }
  }
  return seen;
}

}  // namespace

Validation MarkovGraph::Validate() const {
  if (num_nodes < 2 || num_nodes > kMaxNodes) {
    return FieldError{"nodes", "between 2 and " + std::to_string(kMaxNodes) + " nodes",
                      std::to_string(num_nodes)};
  }
  if (!positions.empty() && positions.size() != static_cast<std::size_t>(num_nodes)) {
    return FieldError{"nodes", "a position for every node or for none", ""};
  }
  if (!(speed > 0.0) || !std::isfinite(speed)) {
    return FieldError{"object_speed", "a finite number > 0", PrintNumber(speed)};
  }
  std::vector<double> row(static_cast<std::size_t>(num_nodes), 0.0);
  std::unordered_set<std::int64_t> present;
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const auto& e = edges[k];
    if (e.from < 0 || e.from >= num_nodes) {
      return FieldError{EdgeField(k, "from"), "the id of a node", std::to_string(e.from)};
    }
    if (e.to < 0 || e.to >= num_nodes) {
      return FieldError{EdgeField(k, "to"), "the id of a node", std::to_string(e.to)};
    }
    if (e.from == e.to) {
      return FieldError{EdgeField(k, "to"), "a node other than `from` (P has a zero diagonal, 4.1)",
                        ""};
    }
    if (!present.insert(static_cast<std::int64_t>(e.from) * num_nodes + e.to).second) {
      return FieldError{EdgeField(k, ""), "at most one edge per ordered pair of nodes", ""};
    }
    if (!(e.probability > 0.0 && e.probability <= 1.0)) {
      return FieldError{EdgeField(k, "probability"), "a number in (0, 1]",
                        PrintNumber(e.probability)};
    }
    if (!(e.length > 0.0) || !std::isfinite(e.length)) {
      return FieldError{EdgeField(k, "length"), "a finite number > 0", PrintNumber(e.length)};
    }
    row[static_cast<std::size_t>(e.from)] += e.probability;
  }
  for (int i = 0; i < num_nodes; ++i) {
    const double s = row[static_cast<std::size_t>(i)];
    if (std::abs(s - 1.0) > kRowSumTolerance) {
      return FieldError{NodeField(i), "outgoing edge probabilities summing to 1 (rows of P, 4.1)",
                        PrintNumber(s)};
    }
  }
  const auto fwd = Reachable(*this, false);
  const auto back = Reachable(*this, true);
  for (int i = 0; i < num_nodes; ++i) {
    if (!fwd[static_cast<std::size_t>(i)] || !back[static_cast<std::size_t>(i)]) {
      return FieldError{NodeField(i),
                        "a node that every node reaches and that reaches every node (an ergodic "
                        "chain, §4.1.2)",
                        ""};
    }
  }
  return std::nullopt;
}

Eigen::MatrixXd MarkovGraph::TransitionMatrix() const {
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(num_nodes, num_nodes);
  for (const auto& e : edges) p(e.from, e.to) = e.probability;
  return p;
}

Eigen::MatrixXd MarkovGraph::TravelTimes() const {
  Eigen::MatrixXd t = Eigen::MatrixXd::Zero(num_nodes, num_nodes);
  for (const auto& e : edges) t(e.from, e.to) = e.length / speed;
  return t;
}

std::vector<Location> MarkovGraph::Locations() const {
  std::vector<Location> out;
  out.reserve(static_cast<std::size_t>(num_nodes) + edges.size());
  for (int i = 0; i < num_nodes; ++i) out.push_back({i, i});
  for (const auto& e : edges) out.push_back({e.from, e.to});
  return out;
}

std::string MarkovGraph::LocationName(const Location& l) {
  if (l.IsNode()) return "node " + std::to_string(l.from + 1);
  return "edge " + std::to_string(l.from + 1) + "->" + std::to_string(l.to + 1);
}

Eigen::VectorXd StationaryDistribution(const Eigen::MatrixXd& p) {
  const Eigen::Index n = p.rows();
  Eigen::MatrixXd a = p.transpose() - Eigen::MatrixXd::Identity(n, n);
  a.row(n - 1).setOnes();
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  b(n - 1) = 1.0;
  return a.fullPivLu().solve(b);
}

std::vector<double> LocationPriors(const MarkovGraph& g, const Eigen::VectorXd& pi) {
  std::vector<double> rho;
  rho.reserve(static_cast<std::size_t>(g.num_nodes) + g.edges.size());
  // (4.33): rho = 2 pi_i1 pbar_i1,i2 with pbar = P + I, divided by 4 (the sum of the printed
  // priors) so that the priors of all locations sum to one.
  for (int i = 0; i < g.num_nodes; ++i) rho.push_back(2.0 * pi(i) / 4.0);
  for (const auto& e : g.edges) rho.push_back(2.0 * pi(e.from) * e.probability / 4.0);
  return rho;
}

Eigen::VectorXd NodeRecurrenceTimes(const MarkovGraph& g) {
  const int n = g.num_nodes;
  const Eigen::MatrixXd p = g.TransitionMatrix();
  const Eigen::MatrixXd t = g.TravelTimes();
  const Eigen::VectorXd c = p.cwiseProduct(t).rowwise().sum();  // (4.60)
  Eigen::VectorXd b(n);
  for (int o = 0; o < n; ++o) {
    // (4.61): the system for s_jo, j != o, with row and column o removed.
    Eigen::MatrixXd m(n - 1, n - 1);
    Eigen::VectorXd co(n - 1);
    for (int r = 0, ri = 0; r < n; ++r) {
      if (r == o) continue;
      co(ri) = c(r);
      for (int k = 0, ki = 0; k < n; ++k) {
        if (k == o) continue;
        m(ri, ki) = (r == k ? 1.0 : 0.0) - p(r, k);
        ++ki;
      }
      ++ri;
    }
    const Eigen::VectorXd s = m.fullPivLu().solve(co);
    // (4.57) with s_oo = 0.
    double bo = c(o);
    for (int j = 0, ji = 0; j < n; ++j) {
      if (j == o) continue;
      bo += p(o, j) * s(ji);
      ++ji;
    }
    b(o) = bo;
  }
  return b;
}

std::vector<double> LocationRecurrenceTimes(const MarkovGraph& g) {
  const Eigen::VectorXd b = NodeRecurrenceTimes(g);
  std::vector<double> out(b.data(), b.data() + b.size());
  for (const auto& e : g.edges) out.push_back(b(e.from) / e.probability);  // (4.62)
  return out;
}

std::vector<Point2> LayoutFromLengths(const MarkovGraph& g) {
  const int n = g.num_nodes;
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd d = Eigen::MatrixXd::Constant(n, n, inf);
  for (int i = 0; i < n; ++i) d(i, i) = 0.0;
  for (const auto& e : g.edges) {
    d(e.from, e.to) = std::min(d(e.from, e.to), e.length);
    d(e.to, e.from) = std::min(d(e.to, e.from), e.length);
  }
  for (int k = 0; k < n; ++k)  // Floyd-Warshall for pairs without an edge
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) d(i, j) = std::min(d(i, j), d(i, k) + d(k, j));
  std::vector<Point2> pos(static_cast<std::size_t>(n));
  bool ok = d.allFinite();
  if (ok) {
    const Eigen::MatrixXd j =
        Eigen::MatrixXd::Identity(n, n) - Eigen::MatrixXd::Constant(n, n, 1.0 / n);
    const Eigen::MatrixXd bm = -0.5 * j * d.cwiseProduct(d) * j;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(bm);
    const auto& ev = es.eigenvalues();  // ascending
    if (n >= 2 && ev(n - 1) > 0.0 && ev(n - 2) > 1e-9 * ev(n - 1)) {
      for (int i = 0; i < n; ++i) {
        pos[static_cast<std::size_t>(i)] =
            Point2(es.eigenvectors()(i, n - 1) * std::sqrt(ev(n - 1)),
                   es.eigenvectors()(i, n - 2) * std::sqrt(ev(n - 2)));
      }
      return pos;
    }
  }
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n;
    pos[static_cast<std::size_t>(i)] = Point2(std::cos(a), std::sin(a));
  }
  return pos;
}

}  // namespace vigil::placement
