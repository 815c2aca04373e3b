// The tours mission (seed §3.2 on the runtime): the schedule `vigil tours` finds, flown by the
// lock-step runtime, pays the cost rate `vigil tours` reports within the error the time step
// adds, meets every deadline and never runs dry; the online plan refuels at depots; purchases are
// priced by the world and survive the recording and the wire.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>

#include "core/fuel/tour_search.h"
#include "services/convert/fuel_convert.h"
#include "services/convert/runtime_convert.h"
#include "services/dds/idl_convert.h"
#include "services/io/input_error.h"
#include "services/io/json_message.h"
#include "services/io/record_codec.h"
#include "sim/components/agent.h"
#include "sim/in_process_runner.h"
#include "sim/mission.h"
#include "sim/run_metrics.h"
#include "sim/tours/tours_mission.h"
#include "tests/support/memory_sink.h"
#include "tests/support/test_support.h"

namespace vigil {
namespace {

/// A shipped fuel scenario as a tours mission: the plan, the step and the time given; the agent
/// starts at the first stationary agent when the file says nowhere.
sim::MissionSpec ToursSpec(const std::string& file, const std::string& plan, double step,
                           double mission_time, sim::Variant variant = sim::Variant::kCentral) {
  const std::string path = test::SourcePath("sim/scenarios/" + file);
  pb::Scenario sc;
  io::LoadJsonMessage(path, &sc);
  auto* r = sc.mutable_runtime();
  r->set_mission("tours"), r->set_plan(plan), r->set_step(step), r->set_mission_time(mission_time);
  r->set_variant(sim::VariantName(variant));
  auto* m = sc.mutable_mobile(0);
  if (m->start_stationary() == 0) m->set_start_stationary(sc.stationary(0).id());
  return convert::ToMissionSpec(sc, path);
}

sim::RunMetrics Fly(const sim::MissionSpec& spec) {
  test::MemorySink sink;
  const auto outcome = sim::RunInProcess(spec, &sink, nullptr);
  EXPECT_EQ(outcome.end_reason, "completed");
  sim::MetricsAccumulator acc(spec);
  for (const auto& e : sink.samples) acc.Add(e);
  return acc.Result();
}

struct RateError {
  double low = 0.0, high = 0.0;  ///< the bounds the time step allows around the schedule's rate
  double error = 0.0;            ///< |measured - schedule|
};

/// Flies `file`'s schedule for `periods` periods at step `dt` and checks the run against the
/// bound of docs/tours.md: each of the L stops of a period waits less than a step, and the command
/// at the end of each route up to three, so the period is at most tau + (L + 3) dt; that waiting
/// burns at most (L + 3) dt f_c of fuel per period, and the fuel targets' margins (one step of
/// burn per stop until the next depot, plus three) move at most (L + 3 m) dt f_c of fuel from the
/// cheapest price to the dearest (m depot visits).
RateError FlyTheSchedule(const std::string& file, double dt, int periods, sim::Variant variant) {
  const auto vigil_tours = convert::LoadFuelScenario(test::SourcePath("sim/scenarios/" + file));
  const auto solved = fuel::Solve(vigil_tours.problem, vigil_tours.options);
  const fuel::PricedSchedule* best = solved.Best();
  EXPECT_NE(best, nullptr);
  if (best == nullptr) return {};
  const double tau = best->duration, rate = best->cost_rate;
  const auto spec = ToursSpec(file, "tours", dt, periods * tau, variant);
  EXPECT_DOUBLE_EQ(sim::SolveScheduleRoute(spec, 0.0).cost_rate, rate) << "the mission's schedule";
  const auto m = Fly(spec);
  EXPECT_EQ(m.missed_deadlines, 0u) << file << " dt " << dt;
  EXPECT_EQ(m.out_of_fuel, 0u) << file << " dt " << dt;
  EXPECT_EQ(m.refused_commands, 0u);
  double c_min = 1e300, c_max = 0.0;
  for (const auto& d : spec.depots)
    c_min = std::min(c_min, d.price), c_max = std::max(c_max, d.price);
  for (const auto& p : m.purchases) {
    const sim::DepotSpec* d = spec.DepotAt(p.node);
    EXPECT_NE(d, nullptr) << "a purchase away from a depot";
    if (d != nullptr) {
      EXPECT_DOUBLE_EQ(p.cost, p.amount * d->price) << "the world prices what was bought";
    }
    EXPECT_LE(p.amount, spec.mobile[0].fuel_capacity + 1e-9);
  }
  const double L = static_cast<double>(best->visits.size());
  const double depots = static_cast<double>(best->legs.size());
  const double fc = spec.mobile[0].consumption_rate;
  RateError e;
  e.low = rate * tau / (tau + (L + 3) * dt);
  e.high = rate + (c_max * (L + 3) + (c_max - c_min) * (L + 3 * depots)) * fc * dt / tau;
  const double measured = m.PeriodicCostRate();
  EXPECT_GE(measured, e.low) << file << " dt " << dt;
  EXPECT_LE(measured, e.high) << file << " dt " << dt;
  e.error = std::abs(measured - rate);
  return e;
}

class ToursSchedule : public ::testing::TestWithParam<sim::Variant> {};

TEST_P(ToursSchedule, FlownForSeveralPeriodsItPaysTheRateVigilToursReportsWithinTheStepsError) {
  // fuel-two-prices: rate 4/3, period 30 (docs/fuel.md derives both by hand).
  const auto coarse = FlyTheSchedule("fuel-two-prices.json", 0.05, 5, GetParam());
  const auto fine = FlyTheSchedule("fuel-two-prices.json", 0.025, 5, GetParam());
  EXPECT_LT(fine.error, coarse.error) << "the error shrinks with the step";
  EXPECT_LT(fine.high - fine.low, coarse.high - coarse.low);
}

TEST_P(ToursSchedule, EveryShippedFuelScenarioFliesItsSchedule) {
  for (const char* file : {"fuel-cheap-detour.json", "fuel-far-cheap.json"})
    FlyTheSchedule(file, 0.05, 4, GetParam());
}

INSTANTIATE_TEST_SUITE_P(Variants, ToursSchedule,
                         ::testing::Values(sim::Variant::kCentral, sim::Variant::kDecentralized),
                         [](const auto& p) { return std::string(sim::VariantName(p.param)); });

TEST(ToursOnline, TheHeuristicRefuelsAtTheDepotsAndNeverRunsDry) {
  const auto spec = ToursSpec("fuel-two-prices.json", "online", 0.05, 300);
  const auto m = Fly(spec);
  EXPECT_EQ(m.out_of_fuel, 0u);
  EXPECT_TRUE(m.AllVisited());
  ASSERT_GE(m.purchases.size(), 5u) << "a 20-unit tank over 300 time units refuels";
  for (const auto& p : m.purchases) EXPECT_NE(spec.DepotAt(p.node), nullptr);
  EXPECT_GT(m.fuel_cost, 0.0);
}

class ToursTeam : public ::testing::TestWithParam<sim::Variant> {};

// tours-team: two agents, no base, two priced depots, the online plan in either variant.
TEST_P(ToursTeam, TwoAgentsKeepEveryDeadlineBuyingFuelAtTheDepots) {
  auto spec = convert::LoadMissionSpec(test::SourcePath("sim/scenarios/tours-team.json"));
  spec.runtime.variant = GetParam();
  const auto m = Fly(spec);
  EXPECT_EQ(m.missed_deadlines, 0u);
  EXPECT_EQ(m.out_of_fuel, 0u);
  std::set<std::uint32_t> buyers;
  for (const auto& p : m.purchases) {
    EXPECT_NE(spec.DepotAt(p.node), nullptr);
    buyers.insert(p.agent);
  }
  EXPECT_EQ(buyers.size(), 2u) << "a 40-unit tank over 200 time units: both agents refuel";
}

INSTANTIATE_TEST_SUITE_P(Variants, ToursTeam,
                         ::testing::Values(sim::Variant::kCentral, sim::Variant::kDecentralized),
                         [](const auto& p) { return std::string(sim::VariantName(p.param)); });

TEST(ToursValidate, BadPlansAreNamedByField) {
  const std::string path = test::SourcePath("sim/scenarios/fuel-two-prices.json");
  auto expect_error = [&](const std::function<void(pb::Scenario*)>& edit,
                          const std::string& field) {
    pb::Scenario sc;
    io::LoadJsonMessage(path, &sc);
    edit(&sc);
    try {
      convert::ToMissionSpec(sc, path);
      ADD_FAILURE() << "accepted; expected an error at " << field;
    } catch (const io::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  expect_error([](pb::Scenario* s) { s->mutable_runtime()->set_plan("fastest"); }, "runtime.plan");
  expect_error(
      [](pb::Scenario* s) {
        *s->add_mobile() = s->mobile(0);
        s->mutable_mobile(1)->set_id(2);
      },
      "mobile");
  expect_error([](pb::Scenario* s) { s->mutable_depots(0)->set_price(-1); }, "depots[0].price");
  expect_error([](pb::Scenario* s) { s->mutable_depots(1)->set_id(1); }, "depots[1].id");
  expect_error([](pb::Scenario* s) { s->clear_depots(); }, "depots");
  // A deadline no schedule can meet: the plan cannot be flown, and says why.
  expect_error([](pb::Scenario* s) { s->mutable_stationary(0)->set_deadline(2); }, "stationary[0]");
}

/// Steps agent 1 of `spec` alone, giving it `command` at step 1; its states after each step.
std::vector<sim::AgentState> FlyAlone(const sim::MissionSpec& spec,
                                      const sim::AgentCommand& command, std::uint64_t steps) {
  sim::AgentComponent agent(spec, *sim::FindMission(spec.runtime.mission), 1);
  std::vector<sim::AgentState> states;
  for (std::uint64_t k = 0; k < steps; ++k) {
    std::vector<sim::Envelope> inbox;
    if (k == 1) {
      sim::Envelope e;
      e.payload = command;
      inbox.push_back(e);
    }
    sim::Outbox out;
    agent.Step({k, static_cast<double>(k) * spec.runtime.step, spec.runtime.step, false, ""}, inbox,
               out);
    for (const auto& p : out.items())
      if (const auto* st = std::get_if<sim::AgentState>(&p)) states.push_back(*st);
  }
  return states;
}

TEST(ToursAgent, ARouteIsFlownWithoutWaitingAndADepotSellsUpToTheTarget) {
  const auto spec = ToursSpec("fuel-two-prices.json", "tours", 0.05, 30);  // starts at A (0, 0)
  // A -> B (6 away) -> E (5) buying up to 12 -> K (5), full tank.
  const sim::AgentCommand route{
      1, 2, 0, 0.0, {{sim::DepotNode(1), 12.0}, {sim::DepotNode(2), 0.0}}};
  const auto states = FlyAlone(spec, route, 400);
  bool at_b = false, waited_between = false;
  double at_e = -1, at_k = -1;
  for (const auto& st : states) {
    if (st.at == 2) at_b = true;
    if (st.at == sim::DepotNode(1)) at_e = st.fuel;
    if (st.at == sim::DepotNode(2) && at_k < 0) at_k = st.fuel;
    if (at_b && at_k < 0 && st.needs_command) waited_between = true;
    EXPECT_LE(st.fuel, 20.0 + 1e-9);
  }
  EXPECT_TRUE(at_b) << "the world sees the visit: the state shows the node";
  EXPECT_FALSE(waited_between) << "no command needed between the legs of a route";
  EXPECT_NEAR(at_e, 12.0, 1e-9) << "bought up to the target at E";
  EXPECT_NEAR(at_k, 20.0, 1e-9) << "target 0: a full tank at K";
  EXPECT_TRUE(states.back().needs_command) << "the route flown, it waits at K";
  // E sells 12 - (20 - 11) and K 20 - (12 - 5), plus what the waits burnt before E (a step at A
  // for the command, the rest of the arrival step at B: at most two steps, 0.1 of fuel).
  EXPECT_GE(states.back().fuel_bought, 3.0 + 13.0);
  EXPECT_LE(states.back().fuel_bought, 3.0 + 13.0 + 2 * 0.05 + 1e-9);
}

TEST(ToursAgent, ARouteNamingANodeThatDoesNotExistIsRefusedWhole) {
  const auto spec = ToursSpec("fuel-two-prices.json", "tours", 0.05, 30);
  const sim::AgentCommand bad{1, 2, 0, 0.0, {{sim::DepotNode(9), 0.0}}};
  const auto states = FlyAlone(spec, bad, 20);
  for (const auto& st : states) EXPECT_EQ(st.at, 1) << "it stays at A";
}

TEST(ToursWire, PurchasesAndRoutesSurviveTheRecordingAndTheIdl) {
  sim::AgentCommand c{1, sim::DepotNode(2), 77, 18.5, {{3, 0.0}, {sim::DepotNode(1), 11.25}}};
  sim::AgentState s;
  s.agent = 1, s.at = sim::DepotNode(2), s.fuel = 20, s.fuel_bought = 42.5;
  for (const sim::Payload& p : {sim::Payload(c), sim::Payload(s)}) {
    sim::Envelope e;
    e.step = 3, e.source = "planner", e.payload = p;
    sim::Envelope back;
    ASSERT_TRUE(io::FromRecord(io::ToRecord(e), &back));
    EXPECT_TRUE(back.payload == e.payload) << "recording";
  }
  sim::Envelope e;
  e.payload = c;
  const auto d = ddsbus::FromIdl(ddsbus::ToIdl(e, c));
  EXPECT_TRUE(std::get<sim::AgentCommand>(d.payload) == c) << "IDL";
  EXPECT_EQ(ddsbus::AgentFromIdl(ddsbus::AgentToIdl(s)), s);
}

}  // namespace
}  // namespace vigil
