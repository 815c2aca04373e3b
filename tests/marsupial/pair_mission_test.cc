// The marsupial pair on the runtime (mission marsupial): the carrier and the passenger fly the
// paths core/marsupial finds, the world integrates (5.74) and (5.79) from their published
// positions, and the run's J agrees with the solver's within the trapezoid rule's error bound at
// two step sizes (docs/marsupial.md, "On the runtime").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "services/convert/marsupial_convert.h"
#include "services/convert/runtime_convert.h"
#include "sim/in_process_runner.h"
#include "sim/marsupial/marsupial_pair.h"
#include "sim/run_metrics.h"
#include "tests/support/memory_sink.h"
#include "tests/support/test_support.h"

namespace vigil {
namespace {

sim::MissionSpec PairSpec(double step) {
  auto spec = convert::LoadMissionSpec(test::SourcePath("sim/scenarios/marsupial-pair.json"));
  spec.runtime.step = step;
  return spec;
}

sim::RunMetrics Fly(const sim::MissionSpec& spec, test::MemorySink* sink) {
  EXPECT_EQ(sim::RunInProcess(spec, sink, nullptr).end_reason, "completed");
  sim::MetricsAccumulator acc(spec);
  for (const auto& e : sink->samples) acc.Add(e);
  return acc.Result();
}

/// Nearest the origin a chain comes (its segments are straight).
double NearestApproach(const marsupial::Chain& c) {
  double r = c.nodes.front().norm();
  for (std::size_t k = 0; k + 1 < c.nodes.size(); ++k) {
    const Point2 a = c.nodes[k], d = c.nodes[k + 1] - a;
    const double f = d.squaredNorm() > 0 ? std::clamp(-a.dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
    r = std::min(r, (a + f * d).norm());
  }
  return r;
}

/// The trapezoid rule's error bound for J over the run: per agent T dt^2 / 12 max|f''| with
/// f = gamma s / r along a straight segment at speed v, |f''| <= 2 gamma s v^2 / r^3; doubled for
/// the step in which I crosses I_f (interpolated linearly).
double TrapezoidBound(const sim::MarsupialPairConfig& c, double dt) {
  const auto& t = sim::SolvedPair(c).trajectory;
  const auto& p = c.problem;
  auto one = [&](const marsupial::AgentParams& a, const marsupial::Chain& chain, double span) {
    const double r = NearestApproach(chain);
    return span * dt * dt / 12.0 * 2.0 * p.sensor_constant * a.signature * a.speed * a.speed /
           (r * r * r);
  };
  return 2.0 * (one(p.carrier, t.carrier, t.final_time) +
                one(p.passenger, t.passenger, t.final_time - t.alpha));
}

TEST(MarsupialPair, TheRunsJAgreesWithTheSolversWithinTheStepsErrorAtTwoStepSizes) {
  double errors[2];
  const double steps[2] = {0.02, 0.01};
  for (int i = 0; i < 2; ++i) {
    const auto spec = PairSpec(steps[i]);
    const auto& c = *spec.ConfigAs<sim::MarsupialPairConfig>();
    const auto& solved = sim::SolvedPair(c);
    test::MemorySink sink;
    const auto m = Fly(spec, &sink);
    ASSERT_TRUE(m.pair_reached) << "I_f within the mission time";
    errors[i] = std::abs(m.pair_cost - solved.cost);
    EXPECT_LE(errors[i], TrapezoidBound(c, steps[i])) << "dt " << steps[i];
    EXPECT_LE(std::abs(m.pair_final_time - solved.trajectory.final_time), steps[i]);
  }
  // Second order: halving the step divides the error by about four.
  EXPECT_GT(errors[0] / errors[1], 3.0);
  EXPECT_LT(errors[0] / errors[1], 5.0);
}

TEST(MarsupialPair, ItsPathsAreTheOnesVigilMarsupialFindsForTheSamePair) {
  // marsupial-pair.json is Table 5.1's A1 (sim/scenarios/marsupial/a1.json) with 8 starts on a
  // grid of 8: the same J as `vigil marsupial` with its defaults, to the solver's agreement.
  const auto spec = PairSpec(0.01);
  const auto& solved = sim::SolvedPair(*spec.ConfigAs<sim::MarsupialPairConfig>());
  const auto a1 =
      convert::LoadMarsupialScenario(test::SourcePath("sim/scenarios/marsupial/a1.json"));
  const auto reference = marsupial::Solve(a1.problem, a1.options);
  ASSERT_TRUE(reference.HasAnswer());
  EXPECT_NEAR(solved.cost, reference.cost, 1e-6 * reference.cost);
  // The agents fly them: at every step each published position is on its solved path.
  test::MemorySink sink;
  Fly(spec, &sink);
  std::size_t checked = 0;
  for (const auto& e : sink.samples) {
    const auto* s = std::get_if<sim::AgentState>(&e.payload);
    if (s == nullptr) continue;
    const Point2 want = sim::PairPosition(solved.trajectory, s->agent == 2, e.time);
    EXPECT_NEAR((Point2(s->x, s->y) - want).norm(), 0.0, 1e-12);
    ++checked;
  }
  EXPECT_GT(checked, 900u);
}

TEST(MarsupialPair, BeforeTheReleaseThePassengerRidesOnTheCarrier) {
  // Table 5.1's B1 (equal cost per information: any release time is optimal, the solver's is
  // after 0): until alpha the passenger is where the carrier is.
  auto spec = PairSpec(0.01);
  auto config =
      std::make_shared<sim::MarsupialPairConfig>(*spec.ConfigAs<sim::MarsupialPairConfig>());
  config->problem.carrier.sensor_quality = 2;
  spec.config = config;
  const auto& t = sim::SolvedPair(*config).trajectory;
  ASSERT_GT(t.alpha, 0.05) << "B1's solver releases after a while";
  for (double time = 0; time < t.alpha; time += 0.01)
    EXPECT_EQ(sim::PairPosition(t, true, time), sim::PairPosition(t, false, time));
  EXPECT_NE(sim::PairPosition(t, true, t.final_time), sim::PairPosition(t, false, t.final_time));
  // J is path independent there (J = gamma s / (k w) I_f = 0.35): the run gets it to rounding.
  test::MemorySink sink;
  const auto m = Fly(spec, &sink);
  ASSERT_TRUE(m.pair_reached);
  EXPECT_NEAR(m.pair_cost, 0.35, 1e-9);
}

}  // namespace
}  // namespace vigil
