// The sensing mission (Chapter 4 on the runtime): `vigil place --write-scenario --template` writes
// it; the runtime's false-alarm and missed-detection rates agree with the study's walk on the same
// placement (`vigil place --walk`) and with the classifier's own probabilities (4.36); readings
// do not depend on who draws them.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "services/convert/runtime_convert.h"
#include "services/io/json_message.h"
#include "sim/in_process_runner.h"
#include "sim/run_metrics.h"
#include "sim/sensing/sensing_mission.h"
#include "tests/support/memory_sink.h"
#include "tests/support/sensing_example.h"
#include "tests/support/test_support.h"

namespace vigil {
namespace {

/// z of two proportions x1/n1 and x2/n2 (pooled variance).
double TwoProportionZ(double x1, double n1, double x2, double n2) {
  const double p = (x1 + x2) / (n1 + n2);
  const double se = std::sqrt(p * (1 - p) * (1 / n1 + 1 / n2));
  return se > 0 ? (x1 / n1 - x2 / n2) / se : 0.0;
}

/// z of x successes in n Bernoulli(p) trials.
double BinomialZ(double x, double n, double p) {
  const double se = std::sqrt(n * p * (1 - p));
  return se > 0 ? (x - n * p) / se : 0.0;
}

TEST(SensingMission, ItsRatesAgreeWithTheStudysWalkAndTheClassifierOnTheSamePlacement) {
  test::ScratchDir dir("sensing-rates");
  const auto placed = test::PlaceSensingExample(dir, 40000);
  ASSERT_FALSE(placed.scenario.empty()) << placed.walk;
  auto spec = convert::LoadMissionSpec(placed.scenario);
  spec.runtime.mission_time = 40000;  // ~7 000 epochs, three sites
  ASSERT_EQ(spec.stationary.size(), 3u);
  test::MemorySink sink;
  ASSERT_EQ(sim::RunInProcess(spec, &sink, nullptr).end_reason, "completed");
  sim::MetricsAccumulator acc(spec);
  for (const auto& e : sink.samples) acc.Add(e);
  const auto m = acc.Result();
  EXPECT_EQ(m.missed_deadlines, 0u);
  ASSERT_EQ(m.sensing.size(), 3u);
  double absent = 0, alarms = 0, present = 0, missed = 0;
  for (const auto& s : m.sensing) {
    // Each site against its own classifier's probabilities (what the study draws from).
    EXPECT_LT(std::abs(BinomialZ(s.false_alarms, s.absent, s.model_false_alarm)), 4.0) << s.id;
    EXPECT_LT(std::abs(BinomialZ(s.missed, s.present, s.model_miss)), 4.0) << s.id;
    EXPECT_GT(s.present, 300u) << "enough passages at site " << s.id;
    EXPECT_GT(s.detections, 0u);
    // A detection waits for the next visit: never longer than the site's revisit deadline.
    EXPECT_LE(s.age_sum / static_cast<double>(s.detections),
              spec.stationary[static_cast<std::size_t>(spec.StationaryIndex(s.id))].deadline);
    absent += s.absent, alarms += s.false_alarms, present += s.present, missed += s.missed;
  }
  // The runtime's pooled rates against the study's walk (`vigil place --walk`, 40 000 steps).
  const double z_fa =
      TwoProportionZ(alarms, absent, placed.walk["false_alarms"], placed.walk["absent"]);
  const double z_md =
      TwoProportionZ(missed, present, placed.walk["misses"], placed.walk["passages"]);
  EXPECT_LT(std::abs(z_fa), 3.5) << alarms << "/" << absent << " vs " << placed.walk;
  EXPECT_LT(std::abs(z_md), 3.5) << missed << "/" << present << " vs " << placed.walk;
}

TEST(SensingMission, ThePlannersClassificationIsTheOneTheRunIsScoredBy) {
  test::ScratchDir dir("sensing-planner");
  const auto placed = test::PlaceSensingExample(dir, 0);
  ASSERT_FALSE(placed.scenario.empty()) << placed.walk;
  auto spec = convert::LoadMissionSpec(placed.scenario);
  spec.runtime.mission_time = 4000;
  test::MemorySink sink;
  ASSERT_EQ(sim::RunInProcess(spec, &sink, nullptr).end_reason, "completed");
  // The planner's coordinator, fed the reports as the planner gets them.
  sim::SensingCoordinator planner(spec);
  sim::MetricsAccumulator acc(spec);
  for (const auto& e : sink.samples) {
    acc.Add(e);
    if (const auto* r = std::get_if<sim::SensorReport>(&e.payload)) {
      sim::Knowledge k;
      k.spec = &spec;
      k.reports = {*r};
      planner.Observe(k);
    }
  }
  std::uint64_t readings = 0, said_present = 0;
  for (const auto& [id, est] : planner.estimates())
    readings += est.readings, said_present += est.detections;
  std::uint64_t scored = 0, scored_present = 0;
  for (const auto& s : acc.Result().sensing)
    scored += s.absent + s.present, scored_present += s.false_alarms + s.detections;
  EXPECT_GT(readings, 500u);
  EXPECT_EQ(readings, scored);
  EXPECT_EQ(said_present, scored_present);
}

TEST(SensingMission, TheReadingsOfAnEpochDoNotDependOnWhoDrawsThem) {
  sim::SensingConfig c;
  const sim::SensingSite site{3, {10.0, 20.0}, 0.2};
  EXPECT_EQ(sim::Readings(c, site, 7, 41, true), sim::Readings(c, site, 7, 41, true));
  EXPECT_NE(sim::Readings(c, site, 7, 41, true), sim::Readings(c, site, 7, 42, true));
  EXPECT_NE(sim::Readings(c, site, 7, 41, false), sim::Readings(c, site, 8, 41, false));
  // The MLE of two independent readings weighs them by 1/σ² (4.10).
  const std::vector<double> z{1.0, 4.0};
  EXPECT_NEAR(sim::Fuse(c, site, z), (1.0 / 10 + 4.0 / 20) / (1.0 / 10 + 1.0 / 20), 1e-12);
}

TEST(SensingMission, ABadSensingSectionIsNamedByField) {
  test::ScratchDir dir("sensing-bad");
  const auto placed = test::PlaceSensingExample(dir, 0);
  ASSERT_FALSE(placed.scenario.empty()) << placed.walk;
  pb::Scenario sc;
  io::LoadJsonMessage(placed.scenario, &sc);
  auto expect_error = [&](pb::Scenario edited, const std::string& field) {
    try {
      convert::ToMissionSpec(edited, "s.json");
      ADD_FAILURE() << "accepted; expected an error at " << field;
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  pb::Scenario a = sc;
  a.mutable_sensing()->mutable_sites(0)->set_prior(1.5);
  expect_error(a, "sensing.sites[0].prior");
  pb::Scenario b = sc;
  b.mutable_sensing()->set_estimator("bayes");
  expect_error(b, "sensing.estimator");
  pb::Scenario c = sc;
  c.mutable_sensing()->mutable_sites()->RemoveLast();
  expect_error(c, "sensing.sites");
  pb::Scenario d = sc;
  d.mutable_sensing()->mutable_transitions(0)->set_to(999);
  expect_error(d, "sensing.transitions[0].to");
}

}  // namespace
}  // namespace vigil
