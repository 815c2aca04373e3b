#include "core/marsupial/necessary_conditions.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace vigil::marsupial {

std::string DegeneracyName(Degeneracy d) {
  switch (d) {
    case Degeneracy::kNone:
      return "none";
    case Degeneracy::kPathIndependentCost:
      return "path_independent_cost";
    case Degeneracy::kCarrierPathNotUnique:
      return "carrier_path_not_unique";
  }
  return "unknown";
}

Degeneracy ClassifyDegeneracy(const MarsupialProblem& problem, bool released, std::string* why) {
  const double rc = problem.CostPerInformation(problem.carrier);
  const double rp = problem.CostPerInformation(problem.passenger);
  if (std::fabs(rc - rp) <= 1e-9 * std::max(rc, rp)) {
    if (why)
      *why = "gamma s / (k w) is " + PrintNumber(rc) +
             " for both agents, so J = " + PrintNumber(rc) +
             " * I_f = " + PrintNumber(rc * problem.information) +
             " for EVERY feasible path: release time and paths are arbitrary (any optimiser output "
             "is 'optimal'); the costates vanish identically, so Theorem 5.2.3 does not apply";
    return Degeneracy::kPathIndependentCost;
  }
  if (!released && rc < rp) {
    if (why)
      *why = "the passenger stays on board (rho_c = " + PrintNumber(rc) +
             " < rho_p = " + PrintNumber(rp) +
             "), and then J = rho_c * I_f for ANY carrier path that gathers I_f: " +
             "the carrier's path is not determined (its costate vanishes)";
    return Degeneracy::kCarrierPathNotUnique;
  }
  if (why)
    *why = "rho_c = " + PrintNumber(rc) + " != rho_p = " + PrintNumber(rp) +
           ": the cost depends on the path and the conditions determine it";
  return Degeneracy::kNone;
}

bool NecessaryConditions::Passed() const {
  return std::all_of(checks.begin(), checks.end(), [](const Check& c) { return c.Passed(); });
}

namespace {

double Cross(const Point2& a, const Point2& b) { return a.x() * b.y() - a.y() * b.x(); }
Point2 Heading(double u) { return Point2(std::cos(u), std::sin(u)); }

/// Costates at the nodes of `chain`: p(node_N) = terminal, dp/dt = -rate * q / r^3 backwards,
/// i.e. p(node_j) = p(node_{j+1}) + rate * int_seg q / r^3 with rate = s gamma - p_I w k.
void BackwardCostate(const Chain& chain, double rate, std::size_t first, std::size_t last,
                     std::vector<Point2>* p) {
  for (std::size_t j = last; j-- > first;)
    (*p)[j] = (*p)[j + 1] - rate * chain.integrals[j].d_start;
}

}  // namespace

NecessaryConditions EvaluateNecessaryConditions(const MarsupialProblem& problem,
                                                const Transcription& tr,
                                                const std::vector<double>& x) {
  NecessaryConditions nc;
  const Trajectory t = tr.Decode(x);
  const auto n = static_cast<std::size_t>(tr.size());
  const auto m = static_cast<std::size_t>(tr.NumConstraints());
  const auto K = static_cast<std::size_t>(tr.grid());
  const double k = problem.reflectivity, gam = problem.sensor_constant;
  const AgentParams& ca = problem.carrier;
  const AgentParams& pa = problem.passenger;
  const bool released = x[1] > 1e-9 * std::max(1e-300, t.final_time / tr.time_scale());
  const bool at_once = released && x[0] <= 1e-9 * t.final_time / tr.time_scale();

  // First-order (KKT) conditions of the program itself, over the variables not on a bound.
  {
    std::vector<double> g(n), jac(m * n), c(m);
    tr.Objective(x, g.data());
    tr.Constraints(x, c.data(), jac.data());
    const auto lb = tr.LowerBounds(), ub = tr.UpperBounds();
    std::vector<std::size_t> free;
    // A phase duration within 1e-9 t_f of zero is on its bound (same rule as `released`).
    const double tiny = 1e-9 * t.final_time / tr.time_scale();
    for (std::size_t i = 0; i < n; ++i) {
      const double margin = i < static_cast<std::size_t>(tr.phases()) ? tiny : 1e-12;
      if (x[i] > lb[i] + margin && x[i] < ub[i] - margin) free.push_back(i);
    }
    Eigen::MatrixXd a(free.size(), m);
    Eigen::VectorXd b(free.size());
    for (std::size_t r = 0; r < free.size(); ++r) {
      b(static_cast<Eigen::Index>(r)) = g[free[r]];
      for (std::size_t q = 0; q < m; ++q)
        a(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(q)) = jac[q * n + free[r]];
    }
    Eigen::VectorXd mu = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(m));
    if (!free.empty()) mu = a.colPivHouseholderQr().solve(b);
    const double res = free.empty() ? 0.0 : (a * mu - b).norm() / std::max(b.norm(), 1e-12);
    nc.p_info_nlp = mu(0) * tr.cost_scale() / problem.information;
    nc.checks.push_back({"kkt_stationarity", "program", res, 1e-5, true,
                         "|grad J - sum mu grad c| / |grad J| over free variables"});
  }

  if (!problem.variant.IsPlain()) {
    nc.checks.push_back({"seed_conditions", "(5.87)-(5.90), Thm 5.2.3", 0.0, 0.0, false,
                         "derived in the seed for the plain §5.2 problem only; with a §5.1 variant "
                         "only the program's KKT conditions are checked"});
    return nc;
  }

  const Point2 xcf = t.carrier.nodes.back(), xpf = t.passenger.nodes.back();
  const double rcf = xcf.norm(), rpf = xpf.norm();
  nc.p_info = released ? gam * (ca.signature / rcf + pa.signature / rpf) /
                             (k * (ca.sensor_quality / rcf + pa.sensor_quality / rpf))
                       : gam * ca.signature / (k * ca.sensor_quality);
  nc.checks.push_back({"p_info", "(5.90)", std::fabs(nc.p_info_nlp - nc.p_info) / nc.p_info, 1e-4,
                       true, "multiplier of I(t_f) = I_f against (5.90)"});

  // Costates, from p(t_f) = 0 (5.87) backwards.
  const double rate_c = gam * ca.signature - nc.p_info * k * ca.sensor_quality;
  const double rate_p = gam * pa.signature - nc.p_info * k * pa.sensor_quality;
  const std::size_t nc_nodes = t.carrier.nodes.size();
  auto& pc = nc.carrier_costate;
  auto& pp = nc.passenger_costate;
  pc.assign(nc_nodes, Point2::Zero());
  pp.assign(K + 1, Point2::Zero());
  BackwardCostate(t.passenger, rate_p, 0, K, &pp);
  BackwardCostate(t.carrier, rate_c, K, nc_nodes - 1, &pc);
  const Point2 pc_plus = pc[K];
  const Point2 pc_minus =
      pc_plus + pp[0];  // jump at release, from the delta x_c(alpha) term of (5.87)
  std::vector<Point2> pc_pre(K + 1, Point2::Zero());
  pc_pre[K] = pc_minus;
  BackwardCostate(t.carrier, rate_c, 0, K, &pc_pre);
  for (std::size_t j = 0; j < K; ++j) pc[j] = pc_pre[j];

  // Hamiltonian (5.81) at every segment start, and at t_f (5.88).
  const double info_c = nc.p_info * k * ca.sensor_quality - gam * ca.signature;  // = -rate_c
  const double info_p = nc.p_info * k * pa.sensor_quality - gam * pa.signature;
  double h_res = 0.0, max_p = 0.0;
  for (const auto& p : pc) max_p = std::max(max_p, p.norm());
  for (const auto& p : pp) max_p = std::max(max_p, p.norm());
  double angle = 0.0;
  bool any_angle = false;
  auto heading_check = [&](const Point2& p, double u) {
    if (p.norm() <= 1e-9 * max_p || max_p == 0.0) return;
    const Point2 e = Heading(u);
    angle = std::max(angle, std::atan2(std::fabs(Cross(e, p)), e.dot(p)));
    any_angle = true;
  };
  for (std::size_t j = 0; j + 1 < nc_nodes; ++j) {
    // Segments of negligible length (a phase that ended at a bound) carry arbitrary headings.
    if (t.carrier.durations[j] <= 1e-9 * t.final_time) continue;
    const Point2 q = t.carrier.nodes[j];
    const double u = t.carrier.headings[j];
    const Point2 p = pc[j];
    double h = p.dot(ca.speed * Heading(u)) + info_c / q.norm();
    double scale = gam * ca.signature / q.norm();
    heading_check(p, u);
    if (j >= K && released && t.passenger.durations[j - K] > 1e-9 * t.final_time) {
      const std::size_t jp = j - K;
      const Point2 qp = t.passenger.nodes[jp];
      const double up = t.passenger.headings[jp];
      h += pp[jp].dot(pa.speed * Heading(up)) + info_p / qp.norm();
      scale += gam * pa.signature / qp.norm();
      heading_check(pp[jp], up);
    }
    h_res = std::max(h_res, std::fabs(h) / scale);
  }
  {
    double h = info_c / rcf, scale = gam * ca.signature / rcf;
    if (released) h += info_p / rpf, scale += gam * pa.signature / rpf;
    h_res = std::max(h_res, std::fabs(h) / scale);
  }
  nc.checks.push_back({"hamiltonian", "(5.81), (5.88)", h_res, 1e-4, true,
                       "max |H| / (gamma s / r) along the path; H is autonomous and H(t_f) = 0"});
  if (any_angle) {
    nc.checks.push_back({"heading_maximises_H", "(5.91)-(5.95)", angle, 1e-3, true,
                         "max angle (rad) between heading and costate, u = atan2(p_y, p_x)"});
  } else {
    nc.checks.push_back({"heading_maximises_H", "(5.91)-(5.95)", 0.0, 1e-3, false,
                         "costates vanish identically: every heading maximises H (singular)"});
  }

  // Sign of (5.83)-(5.86): costate vs. finite-difference sensitivity of the cost-to-go of
  // J - p_I I from the carrier's node in the middle of its post-release (or only) phase.
  {
    const std::size_t i = released ? K + K / 2 : K / 2;
    const Point2 p = pc[i];
    if (p.norm() > 1e-12 * std::max(1.0, max_p) && max_p > 0.0) {
      const double step = 1e-6 * tr.length_scale();
      auto to_go = [&](const Point2& d) {
        double f = 0.0;
        for (std::size_t j = i; j + 1 < nc_nodes; ++j)
          f += rate_c * InverseDistanceIntegral(t.carrier.nodes[j] + d, t.carrier.headings[j],
                                                ca.speed, t.carrier.durations[j])
                            .value;
        if (i <= K)
          for (std::size_t j = 0; j < K; ++j)
            f += rate_p * InverseDistanceIntegral(t.passenger.nodes[j] + d, t.passenger.headings[j],
                                                  pa.speed, t.passenger.durations[j])
                              .value;
        return f;
      };
      Point2 grad;
      for (int d = 0; d < 2; ++d) {
        Point2 e = Point2::Zero();
        e[d] = step;
        grad[d] = (to_go(e) - to_go(-e)) / (2.0 * step);
      }
      const Point2 sensitivity = -grad;  // p = -dV/dx with H = p f - L (5.81)
      nc.sign_error_derived = (sensitivity - p).norm() / p.norm();
      nc.sign_error_printed = (sensitivity + p).norm() / p.norm();
      nc.checks.push_back({"costate_sign", "(5.83)-(5.86)", nc.sign_error_derived, 1e-4, true,
                           "relative error of p = -dV/dx (finite differences) with dp/dt = -dH/dx; "
                           "with the printed sign the error is " +
                               PrintNumber(nc.sign_error_printed)});
    } else {
      nc.checks.push_back({"costate_sign", "(5.83)-(5.86)", 0.0, 1e-4, false,
                           "costate vanishes: nothing to compare"});
    }
  }

  // Theorem 5.2.3: both paths on the line through the origin and x_c0.
  {
    const Point2 dir = problem.carrier_start / problem.carrier_start.norm();
    double off = 0.0;
    for (const auto& q : t.carrier.nodes) off = std::max(off, std::fabs(Cross(q, dir)));
    for (const auto& q : t.passenger.nodes) off = std::max(off, std::fabs(Cross(q, dir)));
    const bool implied = any_angle;
    nc.checks.push_back(
        {"rectilinear_through_origin", "Theorem 5.2.3", off / tr.length_scale(), 1e-4, implied,
         implied ? "max distance of a path node from the line through 0 and x_c0, / r0"
                 : "not implied: the costates vanish, Lemma 5.2.1 divides by p_x = 0"});
  }

  // Release condition: d(J - p_I I)/d alpha = H(alpha+) - H(alpha-) (the delta alpha term of 5.87):
  // = 0 for an interior release, >= 0 for release at once, <= 0 for no release.
  {
    const Point2 xa = t.ReleasePoint();
    const double ra = xa.norm();
    double h_plus = (info_c + info_p) / ra;
    if (released)
      h_plus += pc_plus.dot(ca.speed * Heading(t.carrier.headings[K])) +
                pp[0].dot(pa.speed * Heading(t.passenger.headings[0]));
    double h_minus = info_c / ra;
    if (at_once || !released)
      h_minus += ca.speed * pc_minus.norm();  // heading that maximises H before release
    else
      h_minus += pc_minus.dot(ca.speed * Heading(t.carrier.headings[K - 1]));
    const double jump = h_plus - h_minus;
    const double scale = gam * (ca.signature + pa.signature) / ra;
    double res;
    std::string note;
    if (!released) {
      res = std::max(0.0, jump) / scale;
      note = "no release: requires H(alpha+) - H(alpha-) <= 0; jump = " + PrintNumber(jump / scale);
    } else if (at_once) {
      res = std::max(0.0, -jump) / scale;
      note = "release at once: requires H(alpha+) - H(alpha-) >= 0; jump = " +
             PrintNumber(jump / scale);
    } else {
      res = std::fabs(jump) / scale;
      note = "interior release: requires H(alpha+) = H(alpha-)";
    }
    nc.checks.push_back({"release", "(5.87) delta alpha", res, 1e-5, true, note});
  }
  return nc;
}

}  // namespace vigil::marsupial
