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
  const Variant& var = problem.variant;
  const bool plain = var.IsPlain();
  const auto n = static_cast<std::size_t>(tr.size());
  const auto m = static_cast<std::size_t>(tr.NumConstraints());
  const auto K = static_cast<std::size_t>(tr.grid());
  const double k = problem.reflectivity, gam = problem.sensor_constant;
  const AgentParams& ca = problem.carrier;
  const AgentParams& pa = problem.passenger;
  // A phase duration within 1e-9 t_f of zero is on its bound (same rule as the solver's
  // `released`).
  const double tiny = 1e-9 * t.final_time;
  const bool released = x[1] * tr.time_scale() > tiny;
  const bool at_once = released && x[0] * tr.time_scale() <= tiny;

  // First-order (KKT) conditions of the program itself, over the variables not on a bound; the
  // least-squares multipliers give p_I and the variant's multipliers below.
  Eigen::VectorXd mu = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(m));
  {
    std::vector<double> g(n), jac(m * n), c(m);
    tr.Objective(x, g.data());
    tr.Constraints(x, c.data(), jac.data());
    const auto lb = tr.LowerBounds(), ub = tr.UpperBounds();
    std::vector<std::size_t> free;
    for (std::size_t i = 0; i < n; ++i) {
      const double margin =
          i < static_cast<std::size_t>(tr.phases()) ? tiny / tr.time_scale() : 1e-12;
      if (x[i] > lb[i] + margin && x[i] < ub[i] - margin) free.push_back(i);
    }
    Eigen::MatrixXd a(free.size(), m);
    Eigen::VectorXd b(free.size());
    for (std::size_t r = 0; r < free.size(); ++r) {
      b(static_cast<Eigen::Index>(r)) = g[free[r]];
      for (std::size_t q = 0; q < m; ++q)
        a(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(q)) = jac[q * n + free[r]];
    }
    if (!free.empty()) mu = a.colPivHouseholderQr().solve(b);
    const double res = free.empty() ? 0.0 : (a * mu - b).norm() / std::max(b.norm(), 1e-12);
    nc.checks.push_back({"kkt_stationarity", "program", res, 1e-5, true,
                         "|grad J - sum mu grad c| / |grad J| over free variables"});
  }
  // Multipliers of the unscaled constraints: J - sum lambda_i c_i is stationary.
  const double js = tr.cost_scale(), len = tr.length_scale();
  Eigen::Index row = 0;
  nc.p_info_nlp = mu(row++) * js / problem.information;
  if (var.final_time) ++row;
  auto vec = [&](Eigen::Index r) -> Point2 { return Point2(mu(r), mu(r + 1)) * (js / len); };
  Point2 lam_cf = Point2::Zero(), lam_pf = Point2::Zero(), lam_rec = Point2::Zero();
  Point2 locus_grad = Point2::Zero();
  double lam_locus = 0.0;
  if (var.carrier_final) lam_cf = vec(row), row += 2;
  if (var.passenger_final) lam_pf = vec(row), row += 2;
  const ReleaseLocus& locus = var.release_locus;
  auto locus_value = [&](const Point2& xa) {
    if (locus.kind == ReleaseLocus::Kind::kCircle) return (xa - locus.center).norm() - locus.radius;
    const Point2 dir = locus.direction / locus.direction.norm();
    return Point2(-dir.y(), dir.x()).dot(xa - locus.point);
  };
  if (locus.kind != ReleaseLocus::Kind::kNone) {
    lam_locus = mu(row++) * js / len;
    const Point2 xa = t.ReleasePoint();
    for (int d = 0; d < 2; ++d) {  // gradient of l by central differences (l is simple)
      Point2 e = Point2::Zero();
      e[d] = 1e-7 * len;
      locus_grad[d] = (locus_value(xa + e) - locus_value(xa - e)) / (2e-7 * len);
    }
  }
  if (var.recovery) lam_rec = vec(row), row += 2;

  const Point2 xcf = t.carrier.nodes.back(), xpf = t.passenger.nodes.back();
  const double rcf = xcf.norm(), rpf = xpf.norm();
  if (plain) {
    nc.p_info = released ? gam * (ca.signature / rcf + pa.signature / rpf) /
                               (k * (ca.sensor_quality / rcf + pa.sensor_quality / rpf))
                         : gam * ca.signature / (k * ca.sensor_quality);
    nc.checks.push_back({"p_info", "(5.90)", std::fabs(nc.p_info_nlp - nc.p_info) / nc.p_info, 1e-4,
                         true, "multiplier of I(t_f) = I_f against (5.90)"});
  } else {
    nc.p_info = nc.p_info_nlp;  // (5.90) is derived for free final states only
  }

  // Costates, integrated backwards from the transversality conditions: p(t_f) = 0 (5.87), or the
  // multiplier of a fixed final position (5.32-5.33); at recovery p_p(beta) = lambda_rec and
  // p_c(beta-) = p_c(beta+) - lambda_rec (5.60); at release p_c(alpha-) = p_c(alpha+) + p_p(alpha+)
  // (+ lambda_l grad l on a locus, 5.39).
  const double rate_c = gam * ca.signature - nc.p_info * k * ca.sensor_quality;
  const double rate_p = gam * pa.signature - nc.p_info * k * pa.sensor_quality;
  const std::size_t nodes = t.carrier.nodes.size(), last = nodes - 1;
  auto& pc = nc.carrier_costate;
  auto& pp = nc.passenger_costate;
  pc.assign(nodes, Point2::Zero());
  pp.assign(K + 1, Point2::Zero());
  pc[last] = lam_cf;
  const std::size_t beta_node = static_cast<std::size_t>(tr.RecoveryNode());
  if (var.recovery) {
    BackwardCostate(t.carrier, rate_c, beta_node, last, &pc);
    std::vector<Point2> mid = pc;
    mid[beta_node] = pc[beta_node] - lam_rec;
    BackwardCostate(t.carrier, rate_c, K, beta_node, &mid);
    for (std::size_t j = K; j < beta_node; ++j) pc[j] = mid[j];
    pp[K] = lam_rec;
  } else {
    BackwardCostate(t.carrier, rate_c, K, last, &pc);
    pp[K] = lam_pf;
  }
  BackwardCostate(t.passenger, rate_p, 0, K, &pp);
  const Point2 pc_plus = pc[K];
  const Point2 pc_minus = pc_plus + pp[0] + lam_locus * locus_grad;
  {
    std::vector<Point2> pre = pc;
    pre[K] = pc_minus;
    BackwardCostate(t.carrier, rate_c, 0, K, &pre);
    for (std::size_t j = 0; j < K; ++j) pc[j] = pre[j];
  }

  // Hamiltonian (5.81) on every segment (H is constant along a straight segment whatever its
  // heading, so one value per segment), against H(t_f) = 0 (5.88) or, with t_f fixed, H(t_f).
  const double info_c = nc.p_info * k * ca.sensor_quality - gam * ca.signature;  // = -rate_c
  const double info_p = nc.p_info * k * pa.sensor_quality - gam * pa.signature;
  double max_p = 0.0;
  for (const auto& p : pc) max_p = std::max(max_p, p.norm());
  for (const auto& p : pp) max_p = std::max(max_p, p.norm());
  auto passenger_active = [&](std::size_t j) {  // carrier segment j has the passenger deployed
    return j >= K && j < 2 * K && t.passenger.durations[j - K] > tiny;
  };
  auto segment_h = [&](std::size_t j, double* scale) {
    const Point2 q = t.carrier.nodes[j];
    double h = pc[j].dot(ca.speed * Heading(t.carrier.headings[j])) + info_c / q.norm();
    *scale = gam * ca.signature / q.norm();
    if (passenger_active(j)) {
      const std::size_t jp = j - K;
      const Point2 qp = t.passenger.nodes[jp];
      h += pp[jp].dot(pa.speed * Heading(t.passenger.headings[jp])) + info_p / qp.norm();
      *scale += gam * pa.signature / qp.norm();
    }
    return h;
  };
  double h_ref = 0.0, h_res = 0.0;
  std::size_t last_seg = last;  // last segment of non-negligible length
  while (last_seg > 0 && t.carrier.durations[last_seg - 1] <= tiny) --last_seg;
  if (var.final_time && last_seg > 0) {
    double scale;
    h_ref = segment_h(last_seg - 1, &scale);
  }
  {
    // At t_f itself: carrier (and passenger, if deployed then) with their final costates.
    double h = info_c / rcf + ca.speed * pc[last].norm(), scale = gam * ca.signature / rcf;
    if (released && !var.recovery)
      h += info_p / rpf + pa.speed * pp[K].norm(), scale += gam * pa.signature / rpf;
    h_res = std::fabs(h - h_ref) / scale;
  }
  double gain = 0.0;  // max over segments of (max_u H - H) / (gamma s / r)
  bool any_angle = false;
  // (5.91) on the grid: a segment's heading must maximise H with the segment's mean costate
  // p_bar = p(end) + rate / h * int t q / r^3 dt (the discrete form of u = atan2(p_y, p_x)).
  // Residual: the Hamiltonian a re-heading could gain, v (|p_bar| - p_bar . e), per gamma s / r.
  auto heading_check = [&](const Chain& c, std::size_t j, const Point2& p_end, double rate,
                           double signature) {
    const double h = c.durations[j];
    const SegmentIntegral& s = c.integrals[j];
    const double u = c.headings[j];
    const Point2 e = Heading(u), e_perp(-std::sin(u), std::cos(u));
    // int_0^h t q / r^3 dt = -dE/dd, with dE/dd . e = (h / r(h) - E) / v and dE/dd . e_perp = dE/du
    // / v.
    const Point2 moment = -((h * s.d_duration - s.value) * e + s.d_heading * e_perp) / c.speed;
    const Point2 p_bar = p_end + rate * moment / h;
    if (max_p == 0.0) return;
    any_angle = true;
    const double scale = gam * signature / c.nodes[j].norm();
    gain = std::max(gain, c.speed * (p_bar.norm() - p_bar.dot(e)) / scale);
  };
  for (std::size_t j = 0; j < last; ++j) {
    // Segments of negligible length (a phase that ended at a bound) carry arbitrary headings.
    if (t.carrier.durations[j] <= tiny) continue;
    double scale;
    const double h = segment_h(j, &scale);
    h_res = std::max(h_res, std::fabs(h - h_ref) / scale);
    const Point2 p_end = (j + 1 == beta_node && var.recovery) ? Point2(pc[j + 1] - lam_rec)
                         : (j + 1 == K)                       ? pc_minus
                                                              : pc[j + 1];
    heading_check(t.carrier, j, p_end, rate_c, ca.signature);
    if (passenger_active(j)) heading_check(t.passenger, j - K, pp[j - K + 1], rate_p, pa.signature);
  }
  const bool straight = plain;
  // On a curved optimum (variants) the grid's piecewise-constant headings make H jump at nodes
  // by p . v (e_{j+1} - e_j): the continuous condition is then met only to O(1/grid), so it is
  // reported but is not a verdict; the program's KKT conditions are.
  nc.checks.push_back(
      {"hamiltonian", "(5.81), (5.88)", h_res, 1e-4, straight,
       std::string(var.final_time ? "max |H - H(t_f)|" : "max |H|") +
           " / (gamma s / r) over segments; H is autonomous" +
           (straight ? "" : " (informative: a grid meets it only to O(1/grid) where paths turn)")});
  if (any_angle) {
    nc.checks.push_back({"heading_maximises_H", "(5.91)-(5.95)", gain, straight ? 1e-6 : 1e-2, true,
                         "max (max_u H - H) / (gamma s / r) per segment, with the segment's mean "
                         "costate (u = atan2(p_y, p_x))" +
                             std::string(straight ? "" : "; O(1/grid) where the optimum turns")});
  } else {
    nc.checks.push_back({"heading_maximises_H", "(5.91)-(5.95)", 0.0, 1e-6, false,
                         "costates vanish identically: every heading maximises H (singular)"});
  }

  // Sign of (5.83)-(5.86): costate vs. a finite-difference sensitivity of the cost-to-go V of
  // J - p_I I - sum lambda c, shifting the rest of the mission from one carrier node.
  {
    const std::size_t i = released ? K + K / 2 : K / 2;
    const Point2 p = pc[i];
    if (p.norm() > 1e-12 * std::max(1.0, max_p) && max_p > 0.0) {
      const double step = 1e-6 * len;
      auto to_go = [&](const Point2& d) {
        double f = 0.0;
        for (std::size_t j = i; j < last; ++j)
          f += rate_c * InverseDistanceIntegral(t.carrier.nodes[j] + d, t.carrier.headings[j],
                                                ca.speed, t.carrier.durations[j])
                            .value;
        f -= lam_cf.dot(d);  // x_c(t_f) moves with the carrier
        if (i < K) {         // before release the passenger's whole mission moves too
          for (std::size_t j = 0; j < K; ++j)
            f += rate_p * InverseDistanceIntegral(t.passenger.nodes[j] + d, t.passenger.headings[j],
                                                  pa.speed, t.passenger.durations[j])
                              .value;
          f -= lam_pf.dot(d);
          if (locus.kind != ReleaseLocus::Kind::kNone)
            f -= lam_locus * locus_value(t.ReleasePoint() + d);
        } else if (var.recovery && i < beta_node) {
          f += lam_rec.dot(d);  // x_p(beta) - x_c(beta) changes by -d
        }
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

  // Theorem 5.2.3: both paths on the line through the origin and x_c0 (plain problem only).
  {
    const Point2 dir = problem.carrier_start / problem.carrier_start.norm();
    double off = 0.0;
    for (const auto& q : t.carrier.nodes) off = std::max(off, std::fabs(Cross(q, dir)));
    for (const auto& q : t.passenger.nodes) off = std::max(off, std::fabs(Cross(q, dir)));
    const bool implied = plain && any_angle;
    nc.checks.push_back(
        {"rectilinear_through_origin", "Theorem 5.2.3", off / len, 1e-4, implied,
         implied  ? "max distance of a path node from the line through 0 and x_c0, / r0"
         : !plain ? "not implied: the theorem is derived for the plain §5.2 problem"
                  : "not implied: the costates vanish, Lemma 5.2.1 divides by p_x = 0"});
  }

  // Release condition: d(J - p_I I)/d alpha = H(alpha+) - H(alpha-) (the delta alpha term of 5.87):
  // = 0 for an interior release, >= 0 for release at once, <= 0 for no release. A side without
  // a segment of positive length takes the heading that maximises H.
  auto jump_check = [&](const std::string& name, const std::string& eq, std::size_t node,
                        const Point2& p_minus, const Point2& p_plus, const Point2& pp_at,
                        bool passenger_after) {
    const Point2 xa = t.carrier.nodes[node];
    const double ra = xa.norm();
    double h_plus = info_c / ra + (passenger_after ? info_p / ra : 0.0);
    double h_minus = info_c / ra + (passenger_after ? 0.0 : info_p / ra);
    const bool after = node < last && t.carrier.durations[node] > tiny;
    const bool before = node > 0 && t.carrier.durations[node - 1] > tiny;
    h_plus +=
        after ? p_plus.dot(ca.speed * Heading(t.carrier.headings[node])) : ca.speed * p_plus.norm();
    h_minus += before ? p_minus.dot(ca.speed * Heading(t.carrier.headings[node - 1]))
                      : ca.speed * p_minus.norm();
    if (passenger_after) {
      h_plus += released ? pp_at.dot(pa.speed * Heading(t.passenger.headings[0]))
                         : pa.speed * pp_at.norm();
    } else {
      h_minus += pp_at.dot(pa.speed * Heading(t.passenger.headings[K - 1]));
    }
    const double jump = h_plus - h_minus;
    const double scale = gam * (ca.signature + pa.signature) / ra;
    double res;
    std::string note;
    if (!after) {
      res = std::max(0.0, jump) / scale;
      note = "at the end: requires H(+) - H(-) <= 0; jump = " + PrintNumber(jump / scale);
    } else if (!before) {
      res = std::max(0.0, -jump) / scale;
      note = "at once: requires H(+) - H(-) >= 0; jump = " + PrintNumber(jump / scale);
    } else {
      res = std::fabs(jump) / scale;
      note = "interior: requires H(+) = H(-)";
    }
    nc.checks.push_back({name, eq, res, 1e-5, true, note});
  };
  // With a locus the release must happen on it, so alpha is not free at a bound.
  const bool alpha_free = locus.kind == ReleaseLocus::Kind::kNone || (released && !at_once);
  if (alpha_free) {
    jump_check("release", "(5.87) delta alpha", K, pc_minus, pc_plus, pp[0], true);
  } else {
    nc.checks.push_back({"release", "(5.40)", 0.0, 1e-5, false,
                         "release pinned by the locus at a bound: no condition on alpha"});
  }
  if (var.recovery && released && t.passenger.durations[K - 1] > tiny) {
    jump_check("recovery", "(5.60) delta beta", beta_node, Point2(pc[beta_node] - lam_rec),
               pc[beta_node], pp[K], false);
  }
  return nc;
}

}  // namespace vigil::marsupial
