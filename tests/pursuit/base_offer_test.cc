// Offering the base as a destination (what the planners do when fuel is modelled, seed §3.3.1)
// on the seed's runs, where fuel is ignored: the exhaustive mobileAgentsAction (Algorithm 3.7)
// searches a superset of team actions, so its decision cost never rises, and in some states of a
// real mission it falls (docs/seed-notes.md, "Algorithm 3.7 in-flight agents"). The base is offered
// here by giving every agent a tank that never runs dry (capacity 1e9, consumption 0): nothing else
// of the problem changes. `build/tests/vigil_test_pursuit --gtest_filter='BaseOffer.*'` prints how
// many states cost less with the base offered, and the largest drop.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "core/common/rng.h"
#include "core/pursuit/planner.h"
#include "services/convert/pursuit_convert.h"
#include "sim/pursuit/pursuit_sweep.h"
#include "tests/support/test_support.h"

namespace vigil::pursuit {
namespace {

PursuitProblem WithBaseOffered(PursuitProblem p) {
  for (auto& a : p.agents) {
    a.fuel_capacity = 1e9;
    a.initial_fuel = 1e9;
    a.consumption = 0.0;
  }
  return p;
}

struct Costs {
  double without_base = 0.0, with_base = 0.0;
};

Costs DecisionCosts(const PursuitProblem& p, const PlanRequest& request) {
  const PursuitProblem q = WithBaseOffered(p);
  EXPECT_GT(TeamActions(q, request.state).size(), TeamActions(p, request.state).size());
  const PlanOptions options{.planner = PlannerKind::kAction};
  const PlanResult a = Solve({p, request}, options);
  const PlanResult b = Solve({q, request}, options);
  EXPECT_EQ(a.status, SolveStatus::kOptimal) << a.message;
  EXPECT_EQ(b.status, SolveStatus::kOptimal) << b.message;
  return {a.cost, b.cost};
}

// Seeded states in the middle of a mission on every shipped pursuit scenario: every agent idle
// at a distinct stationary agent, slacks drawn in [-r_i / 2, r_i], the intruder detected at a
// random stationary agent up to t_stale ago, no empty queries.
TEST(BaseOffer, NeverRaisesTheDecisionCost) {
  int states = 0, lower = 0;
  double largest_drop = 0.0;
  for (const char* name : {"pursuit-A2", "pursuit-A3", "pursuit-B1", "pursuit-B2"}) {
    const auto sc = convert::LoadPursuitScenario(
        test::SourcePath(std::string("sim/scenarios/") + name + ".json"));
    for (double depth : {1.0, 1.5}) {
      PursuitProblem p = sc.problem;
      p.search_depth = depth;
      const int n = p.stationary_count();
      Rng rng = MakeRng(sc.seed, 17);
      for (int k = 0; k < 25; ++k) {
        PlanRequest request;
        request.state = InitialState(p);
        request.state.time = 5.0;
        std::vector<int> nodes;
        bool idle = false;
        for (auto& a : request.state.agents) {
          const double kind = Uniform01(rng);
          a.arrival = request.state.time;
          if (kind < 0.25) {
            a.node = p.roads.base();
            idle = true;
            continue;
          }
          int node;
          do {
            node = static_cast<int>(Uniform01(rng) * n);
          } while (std::find(nodes.begin(), nodes.end(), node) != nodes.end());
          nodes.push_back(node);
          a.node = node;
          if (kind < 0.6)
            a.arrival += 0.5 * Uniform01(rng) + 1e-3;  // in flight to `node`
          else
            idle = true;
        }
        if (!idle) request.state.agents[0].arrival = request.state.time;
        for (int i = 0; i < n; ++i) {
          const double r = p.deadlines[static_cast<std::size_t>(i)];
          request.state.slack[static_cast<std::size_t>(i)] = r * (1.5 * Uniform01(rng) - 0.5);
        }
        request.latest = {static_cast<int>(Uniform01(rng) * n),
                          request.state.time - Uniform01(rng) * p.stale_time};
        const Costs c = DecisionCosts(p, request);
        ++states;
        EXPECT_LE(c.with_base, c.without_base + 1e-12) << name << " state " << k;
        if (c.with_base < c.without_base - 1e-12) {
          ++lower;
          if (c.without_base - c.with_base > largest_drop) {
            largest_drop = c.without_base - c.with_base;
            std::printf(
                "%s depth %g state %d: decision cost %.4f with the base offered, %.4f without\n",
                name, depth, k, c.with_base, c.without_base);
          }
        }
      }
    }
  }
  // Random states rarely show it (0 of 200 when this test was written; the mission below does):
  // the count is printed, not asserted.
  std::printf("%d of %d states cost less with the base offered\n", lower, states);
}

// The decisions of one real mission (A2 with costs (beta, gamma) = (1, 30), t_search = 1.5,
// run seed 1, as `vigil sweep replay sim/scenarios/pursuit-A2.json --beta 1 --gamma 30
// --depth 1.5 --seed 1` flies it): each request the authority made is planned again with the
// base offered. Late in that mission (t = 26.69) the base lowers the cost, 1.0665 against 1.0681:
// a base visit does not only waste time.
TEST(BaseOffer, LowersTheDecisionCostInSomeStatesOfAMission) {
  const auto sc = convert::LoadPursuitScenario(test::SourcePath("sim/scenarios/pursuit-A2.json"));
  const PursuitProblem problem = sim::PointProblem(sc.problem, {1.5, 1.0, 30.0});
  sim::PursuitMissionConfig config;
  config.seed = 1;
  config.planner_work_limit = sc.planner_work_limit;
  int decisions = 0, lower = 0;
  config.on_decision = [&](const PlanRequest& request, const PlanResult& r) {
    if (r.status != SolveStatus::kOptimal) return;
    ++decisions;
    const Costs c = DecisionCosts(problem, request);
    EXPECT_NEAR(c.without_base, r.cost, 1e-12);
    EXPECT_LE(c.with_base, c.without_base + 1e-12) << "t = " << request.state.time;
    if (c.with_base < c.without_base - 1e-12) {
      ++lower;
      std::printf(
          "A2 (1, 30), t_search 1.5, seed 1, t = %.4f: decision cost %.6f with the base "
          "offered, %.6f without\n",
          request.state.time, c.with_base, c.without_base);
    }
  };
  sim::RunPursuitMission(problem, config);
  std::printf("%d of %d decisions cost less with the base offered\n", lower, decisions);
  EXPECT_GT(decisions, 10);
  EXPECT_GE(lower, 1);
}

}  // namespace
}  // namespace vigil::pursuit
