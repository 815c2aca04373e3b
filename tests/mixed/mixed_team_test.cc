// The mixed team (docs/mixed.md): sim/scenarios/mixed-team.json, which `vigil place` writes from
// mixed-placement.json and mixed-template.json, flies the placed sensors measuring the intruder,
// two UAVs collecting their readings and buying fuel at priced depots, and a marsupial pair, in
// one set.
#include <gtest/gtest.h>

#include <set>

#include "scenario.pb.h"
#include "services/convert/runtime_convert.h"
#include "services/io/json_message.h"
#include "sim/in_process_runner.h"
#include "sim/marsupial/marsupial_pair.h"
#include "sim/run_metrics.h"
#include "tests/support/memory_sink.h"
#include "tests/support/test_support.h"

namespace vigil {
namespace {

TEST(MixedTeam, TheShippedScenarioIsWhatVigilPlaceWritesFromItsInputAndTemplate) {
  test::ScratchDir dir("mixed-place");
  const auto r =
      test::RunVigil({"place", test::SourcePath("sim/scenarios/mixed-placement.json"),
                      "--objective", "misclassification", "--write-scenario", dir.File("s.json"),
                      "--template", test::SourcePath("sim/scenarios/mixed-template.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  pb::Scenario written, shipped;
  io::LoadJsonMessage(dir.File("s.json"), &written);
  io::LoadJsonMessage(test::SourcePath("sim/scenarios/mixed-team.json"), &shipped);
  EXPECT_EQ(io::ToJson(written), io::ToJson(shipped))
      << "regenerate sim/scenarios/mixed-team.json with the command in docs/mixed.md";
}

TEST(MixedTeam, EveryKindOfAgentDoesItsPartInOneRun) {
  const auto spec = convert::LoadMissionSpec(test::SourcePath("sim/scenarios/mixed-team.json"));
  test::MemorySink sink;
  ASSERT_EQ(sim::RunInProcess(spec, &sink, nullptr).end_reason, "completed");
  sim::MetricsAccumulator acc(spec);
  for (const auto& e : sink.samples) acc.Add(e);
  const auto m = acc.Result();
  // The placed sensors measured the intruder and the UAVs collected and scored their readings.
  ASSERT_EQ(m.sensing.size(), spec.stationary.size());
  std::uint64_t scored = 0;
  for (const auto& s : m.sensing) scored += s.absent + s.present;
  EXPECT_GT(scored, 150u);  // 1000 time units: ~70 epochs at each of three sites
  EXPECT_EQ(m.missed_deadlines, 0u);
  // The UAVs bought fuel at the priced depots and never ran dry.
  EXPECT_EQ(m.out_of_fuel, 0u);
  std::set<std::uint32_t> buyers;
  for (const auto& p : m.purchases) {
    EXPECT_NE(spec.DepotAt(p.node), nullptr);
    buyers.insert(p.agent);
  }
  EXPECT_FALSE(buyers.empty());
  EXPECT_FALSE(buyers.count(3) || buyers.count(4)) << "the pair does not refuel";
  // The pair reached I_f with the solver's J (to the step's error, docs/marsupial.md).
  const auto& solved = sim::SolvedPair(*spec.ConfigAs<sim::MarsupialPairConfig>());
  ASSERT_TRUE(m.pair_reached);
  EXPECT_NEAR(m.pair_cost, solved.cost, 1e-6);
  // Nobody commands the pair; the UAVs are commanded.
  std::set<std::uint32_t> commanded;
  for (const auto& e : sink.samples)
    if (const auto* c = std::get_if<sim::AgentCommand>(&e.payload)) commanded.insert(c->agent);
  EXPECT_EQ(commanded, (std::set<std::uint32_t>{1, 2}));
}

}  // namespace
}  // namespace vigil
