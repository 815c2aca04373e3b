// The shipped scenarios of seed §3.3.7 and the strict conversion of the `pursuit` section.
#include <gtest/gtest.h>

#include "services/convert/pursuit_convert.h"
#include "services/io/input_error.h"
#include "services/io/json_message.h"
#include "tests/support/test_support.h"

namespace vigil {
namespace {

pb::Scenario Load(const std::string& name) {
  pb::Scenario sc;
  io::LoadJsonMessage(test::SourcePath("sim/scenarios/" + name), &sc);
  return sc;
}

TEST(PursuitScenarios, TablesOfTheSeed) {
  struct Expect {
    const char* file;
    int stationary, mobile;
    double agent_speed, mu, sd;
  } cases[] = {{"pursuit-A2.json", 9, 2, 75, 37.5, 1.57},
               {"pursuit-A3.json", 9, 2, 75, 25, 1.57},
               {"pursuit-B1.json", 7, 3, 25, 25, 2.33},
               {"pursuit-B2.json", 7, 3, 50, 25, 2.33}};
  for (const auto& c : cases) {
    const auto sc =
        convert::LoadPursuitScenario(test::SourcePath(std::string("sim/scenarios/") + c.file));
    const auto& p = sc.problem;
    EXPECT_EQ(p.stationary_count(), c.stationary) << c.file;
    EXPECT_EQ(p.agent_count(), c.mobile) << c.file;
    EXPECT_DOUBLE_EQ(p.agents[0].speed, c.agent_speed) << c.file;
    EXPECT_DOUBLE_EQ(p.intruder.speed().mean(), c.mu) << c.file;
    EXPECT_DOUBLE_EQ(p.intruder.speed().sd(), c.sd) << c.file;
    EXPECT_DOUBLE_EQ(p.mission_time, 30.0);
    EXPECT_FALSE(p.FuelModelled());
    EXPECT_DOUBLE_EQ(p.roads.positions().back().x(), 6.0);  // base (6, 6), Table 3.2
    // t_stale: half the mean intruder time between the two farthest stationary agents.
    EXPECT_DOUBLE_EQ(p.stale_time, pursuit::SeedStaleTime(p.roads, p.intruder.speed()));
  }
}

TEST(PursuitScenarios, RoadsAreTheGabrielGraphOfThePositions) {
  for (const char* f : {"pursuit-A2.json", "pursuit-B1.json"}) {
    const auto sc =
        convert::LoadPursuitScenario(test::SourcePath(std::string("sim/scenarios/") + f));
    const auto& roads = sc.problem.roads;
    const auto gabriel = pursuit::GabrielGraph(roads.positions());
    std::size_t arcs = 0;
    for (int i = 0; i < roads.node_count(); ++i) arcs += roads.Arcs(i).size();
    EXPECT_EQ(arcs, 2 * gabriel.size()) << f;
    for (const auto& [a, b] : gabriel)
      EXPECT_GT(roads.RoadLength(a, b), 0.0) << f << " " << a << "-" << b;
  }
}

void ExpectError(pb::Scenario sc, const std::string& field) {
  try {
    convert::PursuitFromScenario(sc, "x.json");
    ADD_FAILURE() << "no error for " << field;
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.file(), "x.json");
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find("expected"), std::string::npos) << e.what();
  }
}

TEST(PursuitConvert, BadFieldsAreNamed) {
  const pb::Scenario good = Load("pursuit-A2.json");
  EXPECT_NO_THROW(convert::PursuitFromScenario(good, "x.json"));
  {
    auto sc = good;
    sc.mutable_stationary(2)->set_deadline(-1);
    ExpectError(sc, "stationary[2].deadline");
  }
  {
    auto sc = good;
    sc.mutable_mobile(1)->set_speed(0);
    ExpectError(sc, "mobile[1].speed");
  }
  {
    auto sc = good;
    sc.mutable_roads(3)->set_to(77);
    ExpectError(sc, "roads[3].to");
  }
  {
    auto sc = good;
    sc.mutable_pursuit()->set_intruder_speed_sd(0);
    ExpectError(sc, "pursuit.intruder_speed_sd");
  }
  {
    auto sc = good;
    sc.mutable_pursuit()->set_planner("greedy");
    ExpectError(sc, "pursuit.planner");
  }
  {
    auto sc = good;
    sc.mutable_pursuit()->set_search_depth(-2);
    ExpectError(sc, "pursuit.search_depth");
  }
  {
    auto sc = good;
    sc.clear_depots();
    ExpectError(sc, "depots");
  }
  {
    auto sc = good;
    sc.clear_pursuit();
    ExpectError(sc, "pursuit");
  }
  {
    auto sc = good;
    auto* e = sc.mutable_pursuit()->add_initial();
    e->set_node(0);
    e->set_probability(1);
    ExpectError(sc, "pursuit.initial[0].node");
  }
  {
    auto sc = good;
    auto* t = sc.mutable_pursuit()->add_transitions();
    t->set_from(6);
    t->set_to(2);  // no road 6-2 in area A
    t->set_probability(1);
    ExpectError(
        sc, "pursuit.transitions[" + std::to_string(sc.pursuit().transitions_size() - 1) + "].to");
  }
  {
    auto sc = good;
    sc.clear_roads();
    ExpectError(sc, "roads");
  }
}

}  // namespace
}  // namespace vigil
