#include "core/marsupial/transcription.h"

#include <algorithm>
#include <cmath>

namespace vigil::marsupial {

double Chain::Integral() const {
  double sum = 0.0;
  for (const auto& s : integrals) sum += s.value;
  return sum;
}

Point2 Trajectory::ReleasePoint() const { return passenger.nodes.front(); }

namespace {

/// Builds nodes, times and segment integrals of a chain whose headings and durations are set.
void Integrate(const Point2& start, double t0, Chain* c) {
  const std::size_t n = c->headings.size();
  c->nodes.assign(n + 1, start);
  c->times.assign(n + 1, t0);
  c->integrals.assign(n, SegmentIntegral{});
  for (std::size_t j = 0; j < n; ++j) {
    const double u = c->headings[j], h = c->durations[j];
    c->integrals[j] = InverseDistanceIntegral(c->nodes[j], u, c->speed, h);
    c->nodes[j + 1] = c->nodes[j] + c->speed * h * Point2(std::cos(u), std::sin(u));
    c->times[j + 1] = c->times[j] + h;
  }
}

struct ChainGrad {
  std::vector<double> du, dh;
  Point2 dstart = Point2::Zero();
};

/// Adjoint sweep: gradient of omega * sum_j E_j + sum_i adj[i] . node_i over the chain's headings,
/// durations and start point. node_{j+1} = node_j + v h_j e(u_j).
ChainGrad Backward(const Chain& c, double omega, const std::vector<Point2>& adj) {
  const std::size_t n = c.headings.size();
  ChainGrad g;
  g.du.assign(n, 0.0);
  g.dh.assign(n, 0.0);
  Point2 lambda = adj[n];  // d F / d node_{j+1}
  for (std::size_t j = n; j-- > 0;) {
    const double u = c.headings[j], h = c.durations[j];
    const Point2 e(std::cos(u), std::sin(u)), e_perp(-std::sin(u), std::cos(u));
    const SegmentIntegral& s = c.integrals[j];
    g.du[j] = omega * s.d_heading + lambda.dot(c.speed * h * e_perp);
    g.dh[j] = omega * s.d_duration + lambda.dot(c.speed * e);
    lambda += omega * s.d_start + adj[j];
  }
  g.dstart = lambda;
  return g;
}

}  // namespace

Transcription::Transcription(const MarsupialProblem& problem, int grid)
    : problem_(problem), grid_(std::max(1, grid)), phases_(problem.variant.recovery ? 3 : 2) {
  length_ = problem_.carrier_start.norm();
  tau_ = length_ / std::max(problem_.carrier.speed, problem_.passenger.speed);
  cost_scale_ = problem_.CostPerInformation(problem_.carrier) * problem_.information;
  const Variant& v = problem_.variant;
  num_constraints_ =
      1 + (v.final_time ? 1 : 0) + (v.carrier_final ? 2 : 0) + (v.passenger_final ? 2 : 0) +
      (v.release_locus.kind != ReleaseLocus::Kind::kNone ? 1 : 0) + (v.recovery ? 2 : 0);
}

std::vector<double> Transcription::LowerBounds() const {
  std::vector<double> lb(static_cast<std::size_t>(size()), -4.0 * M_PI);
  for (int p = 0; p < phases_; ++p) lb[static_cast<std::size_t>(p)] = 0.0;
  return lb;
}

std::vector<double> Transcription::UpperBounds() const {
  std::vector<double> ub(static_cast<std::size_t>(size()), 4.0 * M_PI);
  // Durations: generous cap (the information of a receding agent grows like log t, so a mission
  // can be long, but not beyond exp(600) time scales, which Validate() excludes).
  for (int p = 0; p < phases_; ++p) ub[static_cast<std::size_t>(p)] = 1e6;
  return ub;
}

Trajectory Transcription::Decode(const std::vector<double>& x) const {
  Trajectory t;
  const auto K = static_cast<std::size_t>(grid_);
  const auto P = static_cast<std::size_t>(phases_);
  t.carrier.speed = problem_.carrier.speed;
  t.passenger.speed = problem_.passenger.speed;
  t.carrier.headings.resize(P * K);
  t.carrier.durations.resize(P * K);
  for (std::size_t ph = 0; ph < P; ++ph) {
    const double h = std::max(0.0, x[ph]) * tau_ / static_cast<double>(K);
    for (std::size_t j = 0; j < K; ++j) {
      t.carrier.headings[ph * K + j] = x[P + ph * K + j];
      t.carrier.durations[ph * K + j] = h;
    }
  }
  Integrate(problem_.carrier_start, 0.0, &t.carrier);
  t.alpha = t.carrier.times[K];
  t.beta = t.carrier.times[2 * K];
  t.final_time = t.carrier.times.back();
  t.passenger.headings.assign(x.begin() + static_cast<long>(P * (K + 1)), x.end());
  t.passenger.durations.assign(K, std::max(0.0, x[1]) * tau_ / static_cast<double>(K));
  Integrate(t.carrier.nodes[K], t.alpha, &t.passenger);
  const double ec = t.carrier.Integral(), ep = t.passenger.Integral();
  const auto& c = problem_.carrier;
  const auto& p = problem_.passenger;
  t.information = problem_.reflectivity * (c.sensor_quality * ec + p.sensor_quality * ep);
  t.cost = problem_.sensor_constant * (c.signature * ec + p.signature * ep);
  return t;
}

std::vector<double> Transcription::Accumulate(const Trajectory& t, double wc,
                                              std::vector<Point2> adj_c, double wp,
                                              const std::vector<Point2>& adj_p) const {
  const auto K = static_cast<std::size_t>(grid_);
  const auto P = static_cast<std::size_t>(phases_);
  std::vector<double> g(static_cast<std::size_t>(size()), 0.0);
  const ChainGrad gp = Backward(t.passenger, wp, adj_p);
  adj_c[K] += gp.dstart;  // the passenger starts where the carrier is at alpha (5.69)
  const ChainGrad gc = Backward(t.carrier, wc, adj_c);
  const double scale = tau_ / static_cast<double>(K);
  for (std::size_t j = 0; j < P * K; ++j) {
    g[P + j] = gc.du[j];
    g[j / K] += gc.dh[j] * scale;
  }
  for (std::size_t j = 0; j < K; ++j) {
    g[P * (K + 1) + j] = gp.du[j];
    g[1] += gp.dh[j] * scale;
  }
  return g;
}

void Transcription::IntegralGradients(const Trajectory& t, std::vector<double>* g_carrier,
                                      std::vector<double>* g_passenger) const {
  const std::vector<Point2> zc(t.carrier.nodes.size(), Point2::Zero());
  const std::vector<Point2> zp(t.passenger.nodes.size(), Point2::Zero());
  *g_carrier = Accumulate(t, 1.0, zc, 0.0, zp);
  *g_passenger = Accumulate(t, 0.0, zc, 1.0, zp);
}

double Transcription::Objective(const std::vector<double>& x, double* grad) const {
  const Trajectory t = Decode(x);
  if (grad) {
    std::vector<double> gc, gp;
    IntegralGradients(t, &gc, &gp);
    const double a = problem_.sensor_constant * problem_.carrier.signature / cost_scale_;
    const double b = problem_.sensor_constant * problem_.passenger.signature / cost_scale_;
    for (std::size_t i = 0; i < gc.size(); ++i) grad[i] = a * gc[i] + b * gp[i];
  }
  return t.cost / cost_scale_;
}

void Transcription::Constraints(const std::vector<double>& x, double* result, double* grad) const {
  const Trajectory t = Decode(x);
  const auto n = static_cast<std::size_t>(size());
  const std::vector<Point2> zc(t.carrier.nodes.size(), Point2::Zero());
  const std::vector<Point2> zp(t.passenger.nodes.size(), Point2::Zero());
  std::size_t row = 0;
  auto put_grad = [&](const std::vector<double>& g) {
    if (grad) std::copy(g.begin(), g.end(), grad + row * n);
  };
  const Variant& v = problem_.variant;
  const double k = problem_.reflectivity;
  // (5.75): I(t_f) = I_f.
  result[row] = (t.information - problem_.information) / problem_.information;
  if (grad) {
    const double s = k / problem_.information;
    put_grad(Accumulate(t, s * problem_.carrier.sensor_quality, zc,
                        s * problem_.passenger.sensor_quality, zp));
  }
  ++row;
  if (v.final_time) {
    result[row] = (t.final_time - *v.final_time) / tau_;
    if (grad) {
      std::vector<double> g(n, 0.0);
      for (int p = 0; p < phases_; ++p) g[static_cast<std::size_t>(p)] = 1.0;
      put_grad(g);
    }
    ++row;
  }
  // Position constraints: F = a . node, gradient by the same adjoint sweep.
  auto position_rows = [&](Point2 value, bool carrier_node, std::size_t node,
                           std::size_t recovery_node) {
    for (int d = 0; d < 2; ++d) {
      result[row] = value[d] / length_;
      if (grad) {
        std::vector<Point2> ac = zc, ap = zp;
        Point2 unit = Point2::Zero();
        unit[d] = 1.0 / length_;
        if (carrier_node) {
          ac[node] = unit;
        } else {
          ap[node] = unit;
          if (recovery_node != 0) ac[recovery_node] = -unit;
        }
        put_grad(Accumulate(t, 0.0, ac, 0.0, ap));
      }
      ++row;
    }
  };
  if (v.carrier_final)
    position_rows(t.carrier.nodes.back() - *v.carrier_final, true, t.carrier.nodes.size() - 1, 0);
  if (v.passenger_final)
    position_rows(t.passenger.nodes.back() - *v.passenger_final, false,
                  t.passenger.nodes.size() - 1, 0);
  const ReleaseLocus& l = v.release_locus;
  if (l.kind != ReleaseLocus::Kind::kNone) {
    const Point2 xa = t.ReleasePoint();
    Point2 normal;
    if (l.kind == ReleaseLocus::Kind::kCircle) {
      const Point2 d = xa - l.center;
      result[row] = (d.norm() - l.radius) / length_;
      normal = d.norm() > 0 ? Point2(d / d.norm()) : Point2(1.0, 0.0);
    } else {
      const Point2 dir = l.direction / l.direction.norm();
      normal = Point2(-dir.y(), dir.x());
      result[row] = normal.dot(xa - l.point) / length_;
    }
    if (grad) {
      std::vector<Point2> ac = zc;
      ac[static_cast<std::size_t>(ReleaseNode())] = normal / length_;
      put_grad(Accumulate(t, 0.0, ac, 0.0, zp));
    }
    ++row;
  }
  if (v.recovery) {
    // (5.43): x_p(beta) = x_c(beta).
    position_rows(
        t.passenger.nodes.back() - t.carrier.nodes[static_cast<std::size_t>(RecoveryNode())], false,
        t.passenger.nodes.size() - 1, static_cast<std::size_t>(RecoveryNode()));
  }
}

}  // namespace vigil::marsupial
