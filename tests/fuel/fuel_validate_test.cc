// Bad input names its field (scenario-file names) and what was expected; simple infeasibility
// is stated plainly.
#include <gtest/gtest.h>

#include "core/fuel/tour_search.h"
#include "scenario.pb.h"
#include "services/convert/fuel_convert.h"
#include "services/io/input_error.h"
#include "services/io/json_message.h"
#include "tests/fuel/fuel_test_util.h"

namespace vigil::fuel {
namespace {

std::string FieldOf(const FuelProblem& p) {
  const auto e = p.Validate();
  return e ? e->field : "";
}

TEST(FuelValidate, NamesTheBadField) {
  EXPECT_EQ(FieldOf(testutil::TwoObjectsOneDepot()), "");
  auto p = testutil::TwoObjectsOneDepot();
  p.depots[0].price = -1.0;
  EXPECT_EQ(FieldOf(p), "depots[0].price");
  p = testutil::TwoObjectsOneDepot();
  p.vehicle.capacity = 0.0;
  EXPECT_EQ(FieldOf(p), "mobile[0].fuel_capacity");
  p = testutil::TwoObjectsOneDepot();
  p.vehicle.consumption_rate = 0.0;
  EXPECT_EQ(FieldOf(p), "mobile[0].consumption_rate");
  p = testutil::TwoObjectsOneDepot();
  p.vehicle.speed = -2.0;
  EXPECT_EQ(FieldOf(p), "mobile[0].speed");
  p = testutil::TwoObjectsOneDepot();
  p.objects[1].deadline = 0.0;
  EXPECT_EQ(FieldOf(p), "stationary[1].deadline");
  p = testutil::TwoObjectsOneDepot();
  p.vehicle.initial_fuel = 25.0;
  EXPECT_EQ(FieldOf(p), "mobile[0].initial_fuel");
  p = testutil::TwoObjectsOneDepot();
  p.depots.clear();
  EXPECT_EQ(FieldOf(p), "depots");
  p = testutil::TwoObjectsOneDepot();
  p.depots[0].position = Point2(8, 0);
  EXPECT_EQ(FieldOf(p), "depots[0].position");  // same place as stationary[1]
  p = testutil::TwoObjectsOneDepot();
  p.depots.push_back({2, "far", Point2(100, 100), 1.0});  // beyond v*F/f_c = 12 of every object
  const auto e = p.Validate();
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->field, "depots[1].position");
  EXPECT_NE(e->expected.find("within the range"), std::string::npos) << e->ToString();
  EXPECT_EQ(Solve(p, {}).status, SolveStatus::kInvalid);
}

TEST(FuelValidate, ObjectFartherThanHalfTheEnduranceIsInfeasibleWithAReason) {
  auto p = testutil::TwoObjectsOneDepot();
  p.objects.push_back({3, "remote", Point2(3, 16), 100.0});  // 13.04 from D > 12 / 2
  const FuelResult r = Solve(p, {});
  EXPECT_EQ(r.status, SolveStatus::kInfeasible);
  EXPECT_NE(r.infeasible_reason.find("stationary[2] (remote)"), std::string::npos) << r.message;
  EXPECT_NE(r.infeasible_reason.find("half the endurance"), std::string::npos) << r.message;
}

TEST(FuelValidate, DeadlineShorterThanAnyRoundTripIsInfeasibleWithAReason) {
  auto p = testutil::TwoObjectsOneDepot();
  p.objects[0].deadline = 9.0;  // nearest other location D is 5 away: round trip 10
  const FuelResult r = Solve(p, {});
  EXPECT_EQ(r.status, SolveStatus::kInfeasible);
  EXPECT_NE(r.infeasible_reason.find("stationary[0]"), std::string::npos) << r.message;
}

TEST(FuelValidate, InfeasibleWithoutSimpleReasonSaysTheSearchWasExhausted) {
  auto p = testutil::TwoObjectsOneDepot();
  p.objects[0].deadline = 12.0;  // A needs a visit every 12, but A-D-B-A takes 18
  p.objects[1].deadline = 12.0;
  const FuelResult r = Solve(p, {});
  EXPECT_EQ(r.status, SolveStatus::kInfeasible);
  EXPECT_TRUE(r.infeasible_reason.empty());
  EXPECT_NE(r.message.find("no tour exists"), std::string::npos) << r.message;
}

io::InputError ConvertError(const std::string& json) {
  pb::Scenario s;
  io::ParseJsonMessage(json, "bad.json", &s);
  try {
    convert::FuelScenarioFromProto(s, "bad.json");
  } catch (const io::InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for " << json;
  return io::InputError("", "", "");
}

TEST(FuelConvert, ErrorsNameFileFieldAndExpectation) {
  const std::string objects =
      R"("stationary":[{"id":1,"position":{"x":0,"y":0},"deadline":30},{"id":2,"position":{"x":6,"y":0},"deadline":30}])";
  auto e =
      ConvertError("{" + objects + R"(,"depots":[{"id":1,"position":{"x":3,"y":4},"price":2}]})");
  EXPECT_EQ(e.file(), "bad.json");
  EXPECT_EQ(e.field(), "mobile");
  e = ConvertError(
      "{" + objects +
      R"(,"depots":[{"id":1,"position":{"x":3,"y":4},"price":-2}],"mobile":[{"id":1,"speed":1,"fuel_capacity":20,"consumption_rate":1}]})");
  EXPECT_EQ(e.field(), "depots[0].price");
  EXPECT_NE(
      std::string(e.what()).find("bad.json: depots[0].price: expected a fuel price >= 0, got -2"),
      std::string::npos)
      << e.what();
  e = ConvertError(
      "{" + objects +
      R"(,"depots":[{"id":1,"position":{"x":3,"y":4},"price":2}],"mobile":[{"id":1,"speed":1,"consumption_rate":1}]})");
  EXPECT_EQ(e.field(), "mobile[0].fuel_capacity");
  e = ConvertError(
      "{" + objects +
      R"(,"depots":[{"id":1,"position":{"x":3,"y":4},"price":2}],"mobile":[{"id":1,"speed":1,"fuel_capacity":20,"consumption_rate":1}],"fuel":{"max_cycle_length":100}})");
  EXPECT_EQ(e.field(), "fuel.max_cycle_length");
}

TEST(FuelConvert, DefaultsInitialFuelAndCycleBound) {
  pb::Scenario s;
  io::ParseJsonMessage(
      R"({"stationary":[{"id":1,"position":{"x":0,"y":0},"deadline":30}],"depots":[{"id":1,"position":{"x":3,"y":4},"price":2}],"mobile":[{"id":1,"speed":1,"fuel_capacity":20,"consumption_rate":1}]})",
      "ok.json", &s);
  const auto sc = convert::FuelScenarioFromProto(s, "ok.json");
  EXPECT_EQ(sc.problem.vehicle.initial_fuel, 20.0);
  EXPECT_EQ(sc.options.max_cycle_length, 1u + 1u + 2u);
  s.mutable_fuel()->set_skip_cyclic_search(true);
  EXPECT_EQ(convert::FuelScenarioFromProto(s, "ok.json").options.max_cycle_length, 0u);
}

}  // namespace
}  // namespace vigil::fuel
