#include "core/placement/objective.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

namespace vigil::placement {
namespace {

/// Standard normal CDF.
double Phi(double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); }

struct Gathered {
  std::array<int, kMaxAgents> loc{};
  std::array<std::uint32_t, kMaxAgents> mask{};
  int count = 0;
};

/// Groups a placement by location (linear in g; g <= kMaxAgents).
Gathered Gather(std::span<const int> a) {
  Gathered out;
  for (std::size_t j = 0; j < a.size(); ++j) {
    if (a[j] < 0) continue;
    int k = 0;
    while (k < out.count && out.loc[static_cast<std::size_t>(k)] != a[j]) ++k;
    if (k == out.count) {
      out.loc[static_cast<std::size_t>(k)] = a[j];
      out.mask[static_cast<std::size_t>(k)] = 0;
      ++out.count;
    }
    out.mask[static_cast<std::size_t>(k)] |= 1u << j;
  }
  return out;
}

}  // namespace

std::string ObjectiveName(Objective o) {
  switch (o) {
    case Objective::kFisher:
      return "fisher";
    case Objective::kMisclassification:
      return "misclassification";
    case Objective::kPenalty:
      return "penalty";
  }
  return "?";
}

std::string EstimatorName(Estimator e) { return e == Estimator::kMle ? "mle" : "map"; }

Validation PlacementProblem::Validate() const {
  if (auto e = graph.Validate()) return e;
  const int g = NumAgents();
  if (g < 1 || g > kMaxAgents) {
    return FieldError{"agent_variances", "between 1 and " + std::to_string(kMaxAgents) + " agents",
                      std::to_string(g)};
  }
  for (int j = 0; j < g; ++j) {
    const double v = variances[static_cast<std::size_t>(j)];
    if (!(v > 0.0) || !std::isfinite(v)) {
      return FieldError{FieldPath("agent_variances", static_cast<std::size_t>(j), ""),
                        "a finite variance > 0", PrintNumber(v)};
    }
  }
  if (covariance.size() != 0) {
    if (covariance.rows() != g || covariance.cols() != g) {
      return FieldError{
          "covariance",
          "a " + std::to_string(g) + " x " + std::to_string(g) + " matrix (one row per agent)",
          std::to_string(covariance.size()) + " entries"};
    }
    if (!covariance.allFinite() || (covariance - covariance.transpose()).cwiseAbs().maxCoeff() >
                                       1e-9 * (1.0 + covariance.cwiseAbs().maxCoeff())) {
      return FieldError{"covariance", "a finite symmetric matrix", ""};
    }
    for (int j = 0; j < g; ++j) {
      if (std::abs(covariance(j, j) - variances[static_cast<std::size_t>(j)]) >
          1e-9 * (1.0 + variances[static_cast<std::size_t>(j)])) {
        return FieldError{"covariance",
                          "diagonal entry " + std::to_string(j) + " equal to the agent's variance",
                          PrintNumber(covariance(j, j))};
      }
    }
    Eigen::LLT<Eigen::MatrixXd> llt(covariance);
    if (llt.info() != Eigen::Success) {
      return FieldError{"covariance", "a positive definite matrix", ""};
    }
  }
  if (!(object_mean > 0.0) || !std::isfinite(object_mean)) {
    return FieldError{"object.mean", "the object's property w̄ > 0 (§4.1.2.1)",
                      PrintNumber(object_mean)};
  }
  if (estimator == Estimator::kMap &&
      (!(object_variance > 0.0) || !std::isfinite(object_variance))) {
    return FieldError{"object.variance", "σ_w² > 0 for the MAP estimator (§4.1.2.2)",
                      PrintNumber(object_variance)};
  }
  const int m = graph.num_nodes + static_cast<int>(graph.edges.size());
  if (!allow_colocation && g > m) {
    return FieldError{
        "agent_variances",
        "at most " + std::to_string(m) + " agents (one per location) without colocation",
        std::to_string(g)};
  }
  if (!(tie_tolerance >= 0.0) || !std::isfinite(tie_tolerance)) {
    return FieldError{"tie_tolerance", "a number >= 0", PrintNumber(tie_tolerance)};
  }
  return std::nullopt;
}

double OptimalThreshold(double rho, double w, double var) {
  if (rho <= 0.0) return std::numeric_limits<double>::infinity();
  if (rho >= 1.0) return -std::numeric_limits<double>::infinity();
  return w / 2.0 - var / w * std::log(rho / (1.0 - rho));  // (4.36)
}

ErrorRates ClassifierErrors(double rho, double w, double var) {
  const double beta = OptimalThreshold(rho, w, var);
  const double sigma = std::sqrt(var);
  if (std::isinf(beta)) return beta > 0 ? ErrorRates{1.0, 0.0} : ErrorRates{0.0, 1.0};
  return {Phi((beta - w) / sigma), Phi(-beta / sigma)};
}

namespace {

/// (4.35) from the classifier's error rates at prior ρ.
double MisclassificationOf(double rho, const ErrorRates& e) {
  return rho * e.miss + (1.0 - rho) * e.false_alarm;
}

}  // namespace

double MisclassificationProbability(double rho, double w, double var) {
  return MisclassificationOf(rho, ClassifierErrors(rho, w, var));
}

PlacementEvaluator::PlacementEvaluator(const PlacementProblem& problem) : problem_(problem) {
  const auto& graph = problem_.graph;
  g_ = problem_.NumAgents();
  n_ = graph.num_nodes;
  locations_ = graph.Locations();
  m_ = static_cast<int>(locations_.size());
  pi_ = StationaryDistribution(graph.TransitionMatrix());
  rho_ = LocationPriors(graph, pi_);

  const std::uint32_t masks = 1u << g_;
  var_.assign(masks, std::numeric_limits<double>::infinity());
  for (std::uint32_t s = 1; s < masks; ++s) {
    std::vector<int> idx;
    for (int j = 0; j < g_; ++j)
      if (s & (1u << j)) idx.push_back(j);
    const auto k = static_cast<Eigen::Index>(idx.size());
    Eigen::MatrixXd r = Eigen::MatrixXd::Zero(k, k);
    for (Eigen::Index a = 0; a < k; ++a) {
      for (Eigen::Index b = 0; b < k; ++b) {
        const int ja = idx[static_cast<std::size_t>(a)], jb = idx[static_cast<std::size_t>(b)];
        if (problem_.covariance.size() != 0) {
          r(a, b) = problem_.covariance(ja, jb);
        } else if (a == b) {
          r(a, b) = problem_.variances[static_cast<std::size_t>(ja)];
        }
      }
    }
    var_[s] = FusedVariance(problem_.estimator, r, problem_.object_variance);
  }

  out_weight_.assign(static_cast<std::size_t>(n_), 0.0);
  edge_weight_.assign(static_cast<std::size_t>(m_), 0.0);
  for (std::size_t k = 0; k < graph.edges.size(); ++k) {
    const auto& e = graph.edges[k];
    const double w = e.probability * e.length;
    out_weight_[static_cast<std::size_t>(e.from)] += w;
    edge_weight_[static_cast<std::size_t>(n_) + k] = w;
  }
  SetUpObjective();
}

PlacementEvaluator::PlacementEvaluator(const PlacementEvaluator& model, Objective objective)
    : PlacementEvaluator(model) {
  problem_.objective = objective;
  term_.clear();
  SetUpObjective();
}

bool PlacementEvaluator::Tabulated() const {
  return static_cast<std::uint64_t>(m_) * (1u << g_) <= (1u << 20);
}

void PlacementEvaluator::SetUpObjective() {
  const std::uint32_t masks = 1u << g_;
  if (problem_.objective != Objective::kFisher && errors_.empty() && Tabulated()) {
    errors_.resize(static_cast<std::size_t>(m_) * masks);
    for (int l = 0; l < m_; ++l)
      for (std::uint32_t s = 1; s < masks; ++s)
        errors_[static_cast<std::size_t>(l) * masks + s] =
            ClassifierErrors(rho_[static_cast<std::size_t>(l)], problem_.object_mean, var_[s]);
  }
  switch (problem_.objective) {
    case Objective::kFisher:
      base_ = 0.0;
      break;
    case Objective::kMisclassification:
      base_ = 0.0;
      for (double r : rho_) base_ += r;  // uncovered locations cost their prior (§4.3.3)
      break;
    case Objective::kPenalty:
      base_ = 0.0;  // every node and edge uncovered: error factor 1
      for (int i = 0; i < n_; ++i) base_ += 2.0 * pi_(i) * out_weight_[static_cast<std::size_t>(i)];
      break;
  }
  if (Tabulated()) {
    term_.resize(static_cast<std::size_t>(m_) * masks);
    for (int l = 0; l < m_; ++l)
      for (std::uint32_t s = 1; s < masks; ++s)
        term_[static_cast<std::size_t>(l) * masks + s] = ComputeTerm(l, s);
  }
}

double PlacementEvaluator::CombinedVariance(std::uint32_t mask) const { return var_[mask]; }

ErrorRates PlacementEvaluator::Errors(int l, std::uint32_t mask) const {
  if (!errors_.empty() && mask != 0) return errors_[(static_cast<std::size_t>(l) << g_) + mask];
  return ClassifierErrors(rho_[static_cast<std::size_t>(l)], problem_.object_mean, var_[mask]);
}

double PlacementEvaluator::ComputeTerm(int l, std::uint32_t mask) const {
  const double rho = rho_[static_cast<std::size_t>(l)];
  switch (problem_.objective) {
    case Objective::kFisher:
      return -rho / var_[mask];  // (4.33) with the combined sensor
    case Objective::kMisclassification:
      return MisclassificationOf(rho, Errors(l, mask)) - rho;
    case Objective::kPenalty: {
      const ErrorRates e = Errors(l, mask);
      return e.miss + e.false_alarm;  // the error factor of (4.40)/(4.41)
    }
  }
  return 0.0;
}

double PlacementEvaluator::Cost(std::span<const int> assignment) const {
  const Gathered c = Gather(assignment);
  double cost = base_;
  if (problem_.objective != Objective::kPenalty) {
    for (int k = 0; k < c.count; ++k)
      cost += Term(c.loc[static_cast<std::size_t>(k)], c.mask[static_cast<std::size_t>(k)]);
    return cost;
  }
  // Penalty (4.40)-(4.42), as corrected in docs/seed-notes.md: a covered node i costs
  // f_i pi_i Σ_{uncovered (i,j)} p_ij L_ij, an uncovered node pi_i Σ_j p_ij L_ij (no detection:
  // error factor 1 and nothing known of where the object goes next); edge (i,j) costs
  // f_ij pi_i p_ij L_ij, with f_ij = 1 when uncovered. f = P(miss) + P(false alarm) of the
  // location's combined sensor at its optimal threshold (4.36).
  std::array<int, 2 * kMaxAgents> node{};
  std::array<double, 2 * kMaxAgents> factor{}, covered_out{};
  std::array<bool, 2 * kMaxAgents> node_covered{};
  int nodes = 0;
  auto slot = [&](int i) {
    for (int k = 0; k < nodes; ++k)
      if (node[static_cast<std::size_t>(k)] == i) return k;
    node[static_cast<std::size_t>(nodes)] = i;
    factor[static_cast<std::size_t>(nodes)] = 1.0;
    covered_out[static_cast<std::size_t>(nodes)] = 0.0;
    node_covered[static_cast<std::size_t>(nodes)] = false;
    return nodes++;
  };
  for (int k = 0; k < c.count; ++k) {
    const int l = c.loc[static_cast<std::size_t>(k)];
    const double f = Term(l, c.mask[static_cast<std::size_t>(k)]);
    const Location& loc = locations_[static_cast<std::size_t>(l)];
    const auto s = static_cast<std::size_t>(slot(loc.from));
    if (loc.IsNode()) {
      factor[s] = f;
      node_covered[s] = true;
    } else {
      const double w = edge_weight_[static_cast<std::size_t>(l)];
      covered_out[s] += w;
      cost += (f - 1.0) * pi_(loc.from) * w;
    }
  }
  for (int k = 0; k < nodes; ++k) {
    const auto s = static_cast<std::size_t>(k);
    if (!node_covered[s]) continue;
    const double t = out_weight_[static_cast<std::size_t>(node[s])];
    cost += pi_(node[s]) * (factor[s] * (t - covered_out[s]) - t);
  }
  return cost;
}

PlacementEvaluator::Incremental::Incremental(const PlacementEvaluator& ev)
    : ev_(ev),
      mask_(static_cast<std::size_t>(ev.m_), 0u),
      covered_out_(static_cast<std::size_t>(ev.n_), 0.0),
      cost_(ev.base_),
      penalty_(ev.problem_.objective == Objective::kPenalty) {}

double PlacementEvaluator::Incremental::LocalOf(int l, std::uint32_t mask, std::uint32_t node_mask,
                                                double covered_out) const {
  if (ev_.problem_.objective != Objective::kPenalty) return mask ? ev_.Term(l, mask) : 0.0;
  // Penalty: location l changes its own term and, for an edge, its source node's term.
  const auto& loc = ev_.locations_[static_cast<std::size_t>(l)];
  const int i = loc.from;
  const double t = ev_.out_weight_[static_cast<std::size_t>(i)];
  double v = node_mask ? ev_.Term(i, node_mask) * ev_.pi_(i) * (t - covered_out) : ev_.pi_(i) * t;
  if (!loc.IsNode())
    v += (mask ? ev_.Term(l, mask) : 1.0) * ev_.pi_(i) *
         ev_.edge_weight_[static_cast<std::size_t>(l)];
  return v;
}

double PlacementEvaluator::Incremental::Local(int l) const {
  const auto i = static_cast<std::size_t>(ev_.locations_[static_cast<std::size_t>(l)].from);
  return LocalOf(l, mask_[static_cast<std::size_t>(l)], mask_[i], covered_out_[i]);
}

double PlacementEvaluator::Incremental::PenaltyCostWith(int agent, int l) const {
  const auto& loc = ev_.locations_[static_cast<std::size_t>(l)];
  const auto i = static_cast<std::size_t>(loc.from);
  const std::uint32_t before = mask_[static_cast<std::size_t>(l)];
  const std::uint32_t mask = before | (1u << agent);
  double covered_out = covered_out_[i];
  if (before == 0 && !loc.IsNode()) covered_out += ev_.edge_weight_[static_cast<std::size_t>(l)];
  const double after = LocalOf(l, mask, loc.IsNode() ? mask : mask_[i], covered_out);
  return cost_ + (after - Local(l));
}

void PlacementEvaluator::Incremental::Add(int agent, int l) {
  const double before = Local(l);
  auto& mask = mask_[static_cast<std::size_t>(l)];
  const auto& loc = ev_.locations_[static_cast<std::size_t>(l)];
  if (mask == 0 && !loc.IsNode())
    covered_out_[static_cast<std::size_t>(loc.from)] +=
        ev_.edge_weight_[static_cast<std::size_t>(l)];
  mask |= 1u << agent;
  cost_ += Local(l) - before;
}

void PlacementEvaluator::Incremental::Remove(int agent, int l) {
  const double before = Local(l);
  auto& mask = mask_[static_cast<std::size_t>(l)];
  const auto& loc = ev_.locations_[static_cast<std::size_t>(l)];
  mask &= ~(1u << agent);
  if (mask == 0 && !loc.IsNode())
    covered_out_[static_cast<std::size_t>(loc.from)] -=
        ev_.edge_weight_[static_cast<std::size_t>(l)];
  cost_ += Local(l) - before;
}

double PlacementEvaluator::MinMarginal(int agent) const {
  // Without the term table (large m 2^g) the scan would cost more than it saves: no bound.
  if (term_.empty()) return -std::numeric_limits<double>::infinity();
  const std::uint32_t bit = 1u << agent;
  const std::uint32_t masks = 1u << g_;
  double low = std::numeric_limits<double>::infinity();
  if (problem_.objective != Objective::kPenalty) {
    for (int l = 0; l < m_; ++l) {
      for (std::uint32_t s = 0; s < masks; ++s) {
        if (s & bit) continue;
        low = std::min(low, Term(l, s | bit) - (s ? Term(l, s) : 0.0));
      }
    }
    return low;
  }
  // Penalty: the largest error factor of each node under a mask without `agent` (0 = uncovered).
  std::vector<double> node_factor(static_cast<std::size_t>(n_), 0.0);
  for (int i = 0; i < n_; ++i) {
    for (std::uint32_t s = 1; s < masks; ++s) {
      if (!(s & bit)) {
        node_factor[static_cast<std::size_t>(i)] =
            std::max(node_factor[static_cast<std::size_t>(i)], Term(i, s));
      }
    }
  }
  for (int l = 0; l < m_; ++l) {
    const Location& loc = locations_[static_cast<std::size_t>(l)];
    const int i = loc.from;
    const double pi = pi_(i), t = out_weight_[static_cast<std::size_t>(i)];
    if (loc.IsNode()) {
      // Uncovered -> covered: pi (f (t - co) - t) >= -pi t; covered: (f' - f) pi (t - co).
      low = std::min(low, -pi * t);
      for (std::uint32_t s = 1; s < masks; ++s) {
        if (!(s & bit))
          low = std::min(low, std::min(0.0, (Term(l, s | bit) - Term(l, s)) * pi * t));
      }
    } else {
      const double w = edge_weight_[static_cast<std::size_t>(l)];
      // Uncovered edge: its factor 1 -> f, and w leaves its covered source node's uncovered part.
      low = std::min(low, (Term(l, bit) - 1.0 - node_factor[static_cast<std::size_t>(i)]) * pi * w);
      for (std::uint32_t s = 1; s < masks; ++s) {
        if (!(s & bit)) low = std::min(low, (Term(l, s | bit) - Term(l, s)) * pi * w);
      }
    }
  }
  return low;
}

double PlacementEvaluator::Information(std::span<const int> assignment) const {
  const Gathered c = Gather(assignment);
  double info = 0.0;
  for (int k = 0; k < c.count; ++k) {
    info += rho_[static_cast<std::size_t>(c.loc[static_cast<std::size_t>(k)])] /
            var_[c.mask[static_cast<std::size_t>(k)]];
  }
  return info;
}

double PlacementEvaluator::ValueOfCost(double cost) const {
  return problem_.objective == Objective::kFisher ? -cost : cost;
}

bool PlacementEvaluator::Tied(double a, double b) const {
  const double scale = std::max({1.0, std::abs(a), std::abs(b)});
  return std::abs(a - b) <= problem_.tie_tolerance * scale;
}

std::vector<std::pair<int, std::uint32_t>> PlacementEvaluator::Covered(
    std::span<const int> assignment) const {
  const Gathered c = Gather(assignment);
  std::vector<std::pair<int, std::uint32_t>> out;
  out.reserve(static_cast<std::size_t>(c.count));
  for (int k = 0; k < c.count; ++k)
    out.emplace_back(c.loc[static_cast<std::size_t>(k)], c.mask[static_cast<std::size_t>(k)]);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace vigil::placement
