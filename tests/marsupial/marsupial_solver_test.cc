// The marsupial solver on the twelve scenarios of seed Table 5.1 and on the §5.1 variants: the
// seed's findings that hold (rectilinear motion, immediate release in A and C with the passenger
// moving in and the carrier out), what happens in B (a degenerate instance), multi-start
// agreement, a semi-analytic reference, the necessary conditions and the gradients.
#include "core/marsupial/marsupial_solver.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <string>

#include "core/common/rng.h"
#include "services/convert/marsupial_convert.h"
#include "tests/support/test_support.h"

namespace vigil::marsupial {
namespace {

const char* const kTable[] = {"a1", "a2", "a3", "a4", "b1", "b2",
                              "b3", "b4", "c1", "c2", "c3", "c4"};

MarsupialProblem Load(const std::string& name) {
  return convert::LoadMarsupialScenario(
             test::SourcePath("sim/scenarios/marsupial/" + name + ".json"))
      .problem;
}

/// Fewer starts and a coarser grid than the tool's defaults keep the suite fast; the optimum of
/// the plain problem is radial, which any grid represents exactly.
SolverOptions TestOptions(std::uint64_t seed = 1, int starts = 5) {
  SolverOptions o;
  o.starts = starts;
  o.grid = 6;
  o.seed = seed;
  return o;
}

/// The same ratios as the table under a second normalisation: v_p = 4, w_p = 0.5, s_p = 3 (the
/// dimensionless group I_f v_p / (k w_p) goes from 0.35 to 2.8).
MarsupialProblem Renormalised(MarsupialProblem p) {
  const AgentParams unit = p.passenger;
  p.passenger = {4.0, 0.5, 3.0};
  p.carrier = {p.carrier.speed / unit.speed * 4.0,
               p.carrier.sensor_quality / unit.sensor_quality * 0.5,
               p.carrier.signature / unit.signature * 3.0};
  return p;
}

/// Semi-analytic optimum among immediate releases: carrier straight out, passenger straight in
/// (pointwise the least carrier and the most passenger information), t_f by bisection on
/// I_c(t) + I_p(t) = I_f, J = rho_c I_c + rho_p I_p.
double RadialReferenceCost(const MarsupialProblem& p) {
  const double r0 = p.carrier_start.norm(), k = p.reflectivity;
  const auto& c = p.carrier;
  const auto& q = p.passenger;
  auto ic = [&](double t) { return k * c.sensor_quality * std::log1p(c.speed * t / r0) / c.speed; };
  auto ip = [&](double t) {
    return k * q.sensor_quality * -std::log1p(-q.speed * t / r0) / q.speed;
  };
  double lo = 0.0, hi = r0 / q.speed * (1.0 - 1e-15);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (ic(mid) + ip(mid) < p.information ? lo : hi) = mid;
  }
  const double t = 0.5 * (lo + hi);
  return p.CostPerInformation(c) * ic(t) + p.CostPerInformation(q) * ip(t);
}

void ExpectSeedFindings(const MarsupialProblem& p, const MarsupialResult& r,
                        const std::string& tag) {
  ASSERT_TRUE(r.HasAnswer()) << tag << ": " << r.message;
  const char group = tag[0];
  const double r0 = p.carrier_start.norm();
  if (group == 'b' || group == 'B') {
    // Scenario B: rho_c = gamma s_c / (k w_c) = 2 / 2 = rho_p = 1 / 1. The cost is rho I_f for
    // every feasible path, so the seed's "never deployed, carrier moves away" is one of infinitely
    // many optima; the solver must say so.
    EXPECT_EQ(r.degeneracy, Degeneracy::kPathIndependentCost) << tag;
    EXPECT_NEAR(r.cost, p.CostPerInformation(p.carrier) * p.information, 1e-7 * r.cost) << tag;
    return;
  }
  EXPECT_EQ(r.degeneracy, Degeneracy::kNone) << tag;
  EXPECT_TRUE(r.released_at_once) << tag << ": alpha = " << r.trajectory.alpha;
  EXPECT_TRUE(r.conditions.Passed()) << tag << ": " << r.message;
  for (const auto& c : r.conditions.checks) EXPECT_TRUE(c.Passed()) << tag << " " << c.name;
  // Passenger in, carrier out, monotonically, on the line through the origin (Theorem 5.2.3).
  const Trajectory& t = r.trajectory;
  for (std::size_t i = 1; i < t.passenger.nodes.size(); ++i)
    EXPECT_LT(t.passenger.nodes[i].norm(), t.passenger.nodes[i - 1].norm()) << tag;
  for (std::size_t i = static_cast<std::size_t>(t.passenger.nodes.size());
       i < t.carrier.nodes.size(); ++i)
    EXPECT_GT(t.carrier.nodes[i].norm(), t.carrier.nodes[i - 1].norm()) << tag;
  EXPECT_LT(t.passenger.nodes.back().norm(), r0) << tag;
  EXPECT_GT(t.carrier.nodes.back().norm(), r0) << tag;
  EXPECT_NEAR(r.cost, RadialReferenceCost(p), 1e-7 * r.cost) << tag;
}

TEST(MarsupialTable51, EveryScenarioShowsTheFindingsThatHold) {
  for (const char* name : kTable) {
    const MarsupialProblem p = Load(name);
    ExpectSeedFindings(p, Solve(p, TestOptions()), name);
  }
}

TEST(MarsupialTable51, QualitativeResultDoesNotDependOnTheNormalisation) {
  for (const char* name : kTable) {
    const MarsupialProblem p = Renormalised(Load(name));
    ExpectSeedFindings(p, Solve(p, TestOptions(3)), std::string(name) + " (v_p=4, w_p=0.5, s_p=3)");
  }
}

TEST(MarsupialTable51, BestCostFromDifferentSeedsAgrees) {
  for (const char* name : kTable) {
    const MarsupialProblem p = Load(name);
    const MarsupialResult a = Solve(p, TestOptions(11, 4)), b = Solve(p, TestOptions(12, 4));
    ASSERT_TRUE(a.HasAnswer() && b.HasAnswer()) << name;
    EXPECT_NEAR(a.cost, b.cost, 1e-6 * a.cost) << name;
  }
}

TEST(MarsupialTable51, InitialPositionOnlyRotatesAndScalesTheSolution) {
  // J and the information are invariant under x -> mu R x, t -> mu t, so A1-A4 cost the same and
  // t_f scales with r0.
  const MarsupialResult a1 = Solve(Load("a1"), TestOptions()),
                        a3 = Solve(Load("a3"), TestOptions());
  EXPECT_NEAR(a1.cost, a3.cost, 1e-7 * a1.cost);
  const double scale = Load("a3").carrier_start.norm() / Load("a1").carrier_start.norm();
  EXPECT_NEAR(a3.trajectory.final_time, scale * a1.trajectory.final_time,
              1e-5 * a3.trajectory.final_time);
}

TEST(MarsupialDegeneracy, EqualRatiosMakeEveryFeasiblePathCostTheSame) {
  // Scenario B: random paths, stretched in time until they gather exactly I_f, all cost rho I_f.
  const MarsupialProblem p = Load("b2");
  const Transcription tr(p, 6);
  const double expected = p.CostPerInformation(p.carrier) * p.information;
  int checked = 0;
  for (std::uint64_t s = 0; s < 60; ++s) {
    std::vector<double> x = RandomStart(tr, 5, s);
    // Bisection on a common time stretch factor of all phases.
    double lo = 0.0, hi = 1.0;
    auto info = [&](double f) {
      std::vector<double> y = x;
      for (int ph = 0; ph < tr.phases(); ++ph) y[static_cast<std::size_t>(ph)] *= f;
      return tr.Decode(y).information;
    };
    while (info(hi) < p.information && hi < 1e6) hi *= 2.0;
    if (!(info(hi) >= p.information) || !std::isfinite(info(hi))) continue;
    for (int i = 0; i < 100; ++i)
      ((info(0.5 * (lo + hi)) < p.information) ? lo : hi) = 0.5 * (lo + hi);
    for (int ph = 0; ph < tr.phases(); ++ph) x[static_cast<std::size_t>(ph)] *= hi;
    const Trajectory t = tr.Decode(x);
    EXPECT_NEAR(t.information, p.information, 1e-9);
    EXPECT_NEAR(t.cost, expected, 1e-8) << "start " << s;
    ++checked;
  }
  EXPECT_GT(checked, 40);
}

TEST(MarsupialDegeneracy, CheaperCarrierNeverReleasesAndItsPathIsFree) {
  MarsupialProblem p = Load("a1");
  p.carrier.signature = 0.2;  // rho_c = 0.2 / 0.5 = 0.4 < rho_p = 1
  const MarsupialResult r = Solve(p, TestOptions());
  ASSERT_TRUE(r.HasAnswer());
  EXPECT_FALSE(r.released);
  EXPECT_EQ(r.degeneracy, Degeneracy::kCarrierPathNotUnique);
  EXPECT_NEAR(r.cost, 0.4 * p.information, 1e-7);
  EXPECT_TRUE(r.conditions.Passed()) << r.message;
}

TEST(MarsupialConditions, PrintedCostateSignIsWrongAndTheDerivedOneMatches) {
  const MarsupialResult r = Solve(Load("a2"), TestOptions());
  ASSERT_TRUE(r.HasAnswer());
  EXPECT_LT(r.conditions.sign_error_derived, 1e-4);
  EXPECT_NEAR(r.conditions.sign_error_printed, 2.0, 1e-3);  // p_printed = -p
  EXPECT_NEAR(r.conditions.p_info, r.conditions.p_info_nlp, 1e-5 * r.conditions.p_info);
}

TEST(MarsupialConditions, ANonOptimalPointIsFlagged) {
  // A feasible but clearly non-optimal point (release at once, both agents moving sideways).
  const MarsupialProblem p = Load("a1");
  const Transcription tr(p, 4);
  std::vector<double> x(static_cast<std::size_t>(tr.size()), 0.3);
  x.at(0) = 0.0;
  double lo = 0.0, hi = 50.0;
  for (int i = 0; i < 200; ++i) {
    x[1] = 0.5 * (lo + hi);
    (tr.Decode(x).information < p.information ? lo : hi) = x[1];
  }
  const NecessaryConditions nc = EvaluateNecessaryConditions(p, tr, x);
  EXPECT_FALSE(nc.Passed());
}

/// Max |analytic - central difference| / scale over all components.
void ExpectGradientsMatch(const Transcription& tr, const std::vector<double>& x,
                          const std::string& tag) {
  const auto n = static_cast<std::size_t>(tr.size());
  const auto m = static_cast<std::size_t>(tr.NumConstraints());
  std::vector<double> g(n), jac(m * n), c(m), cp(m), cm(m);
  const double f = tr.Objective(x, g.data());
  ASSERT_TRUE(std::isfinite(f)) << tag;
  tr.Constraints(x, c.data(), jac.data());
  for (std::size_t i = 0; i < n; ++i) {
    const double eps = 1e-6 * std::max(1.0, std::fabs(x[i]));
    std::vector<double> xp = x, xm = x;
    xp[i] += eps;
    xm[i] -= eps;
    const double fd = (tr.Objective(xp, nullptr) - tr.Objective(xm, nullptr)) / (2 * eps);
    EXPECT_NEAR(g[i], fd, 1e-5 * std::max(1.0, std::fabs(fd))) << tag << " objective d/dx" << i;
    tr.Constraints(xp, cp.data(), nullptr);
    tr.Constraints(xm, cm.data(), nullptr);
    for (std::size_t r = 0; r < m; ++r) {
      const double fdc = (cp[r] - cm[r]) / (2 * eps);
      EXPECT_NEAR(jac[r * n + i], fdc, 1e-5 * std::max(1.0, std::fabs(fdc)))
          << tag << " constraint " << r << " d/dx" << i;
    }
  }
}

MarsupialProblem AllVariants() {
  MarsupialProblem p = Load("a1");
  p.variant.final_time = 12.0;
  p.variant.carrier_final = Point2(-20.0, 30.0);
  p.variant.release_locus.kind = ReleaseLocus::Kind::kCircle;
  p.variant.release_locus.center = Point2(0.0, 0.0);
  p.variant.release_locus.radius = 15.0;
  p.variant.recovery = true;
  return p;
}

TEST(MarsupialTranscription, AnalyticGradientsMatchFiniteDifferences) {
  MarsupialProblem line = AllVariants();
  line.variant.recovery = false;
  line.variant.passenger_final = Point2(3.0, 4.0);
  line.variant.release_locus.kind = ReleaseLocus::Kind::kLine;
  line.variant.release_locus.point = Point2(0.0, 10.0);
  line.variant.release_locus.direction = Point2(1.0, 1.0);
  for (const auto& [tag, p] : {std::pair{std::string("plain"), Load("c2")},
                               std::pair{std::string("all variants"), AllVariants()},
                               std::pair{std::string("line locus"), line}}) {
    const Transcription tr(p, 5);
    int checked = 0;
    for (std::uint64_t s = 0; s < 6; ++s) {
      std::vector<double> x = RandomStart(tr, 9, s);
      for (int ph = 0; ph < tr.phases(); ++ph) x[static_cast<std::size_t>(ph)] += 0.05;  // interior
      if (!std::isfinite(tr.Objective(x, nullptr))) continue;
      ExpectGradientsMatch(tr, x, tag + " start " + std::to_string(s));
      ++checked;
    }
    EXPECT_GE(checked, 4) << tag;
  }
}

TEST(MarsupialVariants, ConstraintsOfEachVariantHoldAtTheSolution) {
  struct Case {
    std::string tag;
    MarsupialProblem p;
  };
  std::vector<Case> cases;
  MarsupialProblem base = Load("a1");
  {
    MarsupialProblem p = base;
    p.variant.final_time = 8.0;
    cases.push_back({"fixed final time", p});
  }
  {
    MarsupialProblem p = base;
    p.variant.carrier_final = Point2(-10.0, 25.0);
    p.variant.passenger_final = Point2(-4.0, 17.0);  // closer than a straight run needs: loiter
    cases.push_back({"fixed final positions", p});
  }
  {
    MarsupialProblem p = base;
    p.variant.release_locus.kind = ReleaseLocus::Kind::kCircle;
    p.variant.release_locus.radius = 17.0;
    cases.push_back({"release on a circle", p});
  }
  {
    MarsupialProblem p = base;
    p.variant.recovery = true;
    cases.push_back({"recovery", p});
  }
  for (const auto& c : cases) {
    SolverOptions o = TestOptions(2, 8);
    const MarsupialResult r = Solve(c.p, o);
    ASSERT_TRUE(r.HasAnswer()) << c.tag << ": " << r.message;
    const Trajectory& t = r.trajectory;
    const Variant& v = c.p.variant;
    EXPECT_NEAR(t.information, c.p.information, 1e-7) << c.tag;
    if (v.final_time) {
      EXPECT_NEAR(t.final_time, *v.final_time, 1e-6) << c.tag;
    }
    if (v.carrier_final) {
      EXPECT_LT((t.carrier.nodes.back() - *v.carrier_final).norm(), 1e-5) << c.tag;
    }
    if (v.passenger_final) {
      EXPECT_LT((t.passenger.nodes.back() - *v.passenger_final).norm(), 1e-5) << c.tag;
    }
    if (v.release_locus.kind == ReleaseLocus::Kind::kCircle) {
      EXPECT_NEAR(t.ReleasePoint().norm(), v.release_locus.radius, 1e-5) << c.tag;
    }
    if (v.recovery) {
      const Point2 at_beta = t.carrier.nodes[static_cast<std::size_t>(2 * o.grid)];
      EXPECT_LT((t.passenger.nodes.back() - at_beta).norm(), 1e-5) << c.tag;
      EXPECT_TRUE(r.released) << c.tag;
    }
    // Only the program's own first-order conditions apply to the variants.
    EXPECT_TRUE(r.conditions.Passed()) << c.tag << ": " << r.conditions.checks[0].residual;
    // A constraint can only cost: never cheaper than the plain optimum.
    EXPECT_GE(r.cost, RadialReferenceCost(base) * (1.0 - 1e-7)) << c.tag;
  }
}

TEST(MarsupialSolver, StopConditionIsHonoured) {
  std::atomic<bool> flag{true};
  const MarsupialResult r = Solve(Load("a1"), TestOptions(), StopCondition::OnFlag(&flag));
  EXPECT_EQ(r.status, SolveStatus::kStopped);
}

TEST(MarsupialSolver, SameSeedSameAnswer) {
  const MarsupialResult a = Solve(Load("c4"), TestOptions(7, 3)),
                        b = Solve(Load("c4"), TestOptions(7, 3));
  EXPECT_EQ(a.x, b.x);
}

TEST(MarsupialProblem, ValidateNamesTheField) {
  MarsupialProblem p = Load("a1");
  p.passenger.sensor_quality = -1.0;
  ASSERT_TRUE(p.Validate().has_value());
  EXPECT_EQ(p.Validate()->field, "passenger.sensor_quality");
  p = Load("a1");
  p.carrier_start = Point2(0.0, 0.0);
  EXPECT_EQ(p.Validate()->field, "carrier_start");
  p = Load("a1");
  p.variant.release_locus.kind = ReleaseLocus::Kind::kLine;
  p.variant.release_locus.direction = Point2(0.0, 0.0);
  EXPECT_EQ(p.Validate()->field, "variant.release_locus.direction");
  const MarsupialResult r = Solve(p, TestOptions());
  EXPECT_EQ(r.status, SolveStatus::kInvalid);
}

}  // namespace
}  // namespace vigil::marsupial
