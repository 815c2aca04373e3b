// Each mission owns its configuration: the two registries (sim/mission.cc, the missions; and
// services/convert/mission_configs.cc, their scenario readers) name the same missions, and what a
// scenario says reaches the mission as its own MissionConfig.
#include "services/convert/mission_configs.h"

#include <gtest/gtest.h>

#include "services/convert/runtime_convert.h"
#include "services/io/input_error.h"
#include "services/io/json_message.h"
#include "sim/mission.h"
#include "sim/pursuit/pursuit_setup.h"
#include "sim/visitation/visitation_config.h"
#include "tests/support/test_support.h"

namespace vigil {
namespace {

TEST(MissionConfigs, EveryMissionHasItsReaderLine) {
  std::vector<std::string> readers;
  for (const auto& e : convert::MissionConfigReaders()) readers.push_back(e.mission);
  EXPECT_EQ(readers, sim::MissionNames());
}

TEST(MissionConfigs, VisitationReadsItsRuntimeFields) {
  const auto spec =
      convert::LoadMissionSpec(test::SourcePath("sim/scenarios/visitation-team.json"));
  const auto* c = spec.ConfigAs<sim::VisitationConfig>();
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(spec.ConfigAs<sim::PursuitSetup>(), nullptr);
  EXPECT_EQ(c->heuristic, "edf");
  // Without a config the mission flies its defaults.
  sim::MissionSpec bare;
  EXPECT_EQ(sim::VisitationConfig::Of(bare).heuristic, "edf");
  EXPECT_EQ(sim::VisitationConfig::Of(bare).fuel_reserve, 0.0);
}

TEST(MissionConfigs, PursuitReadsItsSection) {
  const auto spec = convert::LoadMissionSpec(test::SourcePath("sim/scenarios/pursuit-A2.json"));
  const auto* setup = spec.ConfigAs<sim::PursuitSetup>();
  ASSERT_NE(setup, nullptr);
  EXPECT_EQ(setup->problem.stationary_count(), static_cast<int>(spec.stationary.size()));
  EXPECT_EQ(spec.ConfigAs<sim::VisitationConfig>(), nullptr);
}

TEST(MissionConfigs, BadVisitationFieldsNameTheScenarioField) {
  const std::string path = test::SourcePath("sim/scenarios/visitation-team.json");
  auto field_of = [&](auto edit) {
    pb::Scenario copy;
    io::LoadJsonMessage(path, &copy);
    edit(copy);
    try {
      convert::ToMissionSpec(copy, "s.json");
    } catch (const io::InputError& e) {
      return e.field();
    }
    return std::string();
  };
  EXPECT_EQ(field_of([](pb::Scenario& s) { s.mutable_runtime()->set_heuristic("mm0"); }),
            "runtime.heuristic");
  EXPECT_EQ(field_of([](pb::Scenario& s) { s.mutable_runtime()->set_fuel_reserve(-1); }),
            "runtime.fuel_reserve");
  EXPECT_EQ(field_of([](pb::Scenario&) {}), "");
}

}  // namespace
}  // namespace vigil
