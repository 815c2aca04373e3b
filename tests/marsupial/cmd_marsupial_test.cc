// `vigil marsupial`: the real executable on shipped scenarios and on bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "tests/support/test_support.h"

namespace vigil::test {
namespace {

std::string Scenario(const std::string& name) {
  return SourcePath("sim/scenarios/marsupial/" + name + ".json");
}

TEST(CmdMarsupial, SolvesA1WritesJsonAndPlot) {
  ScratchDir dir("marsupial");
  const auto r = RunVigil({"marsupial", Scenario("a1"), "--starts", "3", "--grid", "5", "--quiet",
                           "--json", dir.File("out.json"), "--plot", dir.File("paths.png")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("released at once"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("rectilinear_through_origin"), std::string::npos);
  const auto doc = nlohmann::json::parse(ReadTextFile(dir.File("out.json")));
  EXPECT_TRUE(doc["success"].get<bool>());
  EXPECT_TRUE(doc["released_at_once"].get<bool>());
  EXPECT_EQ(doc["degeneracy"], "none");
  EXPECT_GT(doc["carrier_final"]["y"].get<double>(), 20.0);    // away from the object
  EXPECT_LT(doc["passenger_final"]["y"].get<double>(), 20.0);  // towards it
  EXPECT_GT(std::filesystem::file_size(dir.File("paths.png")), 1000u);
}

TEST(CmdMarsupial, ScenarioBIsReportedDegenerate) {
  ScratchDir dir("marsupial");
  const auto r = RunVigil({"marsupial", Scenario("b3"), "--starts", "2", "--grid", "4", "--quiet",
                           "--json", dir.File("out.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("path_independent_cost"), std::string::npos) << r.out;
  const auto doc = nlohmann::json::parse(ReadTextFile(dir.File("out.json")));
  EXPECT_EQ(doc["degeneracy"], "path_independent_cost");
  EXPECT_NEAR(doc["cost"].get<double>(), 0.35, 1e-7);
}

TEST(CmdMarsupial, BadInputNamesFileFieldAndExpectedValue) {
  ScratchDir dir("marsupial");
  const std::string bad = dir.File("bad.json");
  WriteTextFile(bad, R"({"carrier_start": {"x": -5, "y": 20},
    "carrier": {"speed": 0, "sensor_quality": 0.5, "signature": 2},
    "passenger": {"speed": 1, "sensor_quality": 1, "signature": 1},
    "reflectivity": 1, "sensor_constant": 1, "information": 0.35})");
  auto r = RunVigil({"marsupial", bad, "--json", dir.File("out.json")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("carrier.speed"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("> 0"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("out.json")));

  WriteTextFile(bad, R"({"carrier_start": {"x": 1, "y": 1}, "carrier": {}, "passenger": {},
    "speeed": 3})");
  r = RunVigil({"marsupial", bad});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("speeed"), std::string::npos) << r.err;

  WriteTextFile(bad, R"({"carrier_start": {"x": -5, "y": 20},
    "carrier": {"speed": 2, "sensor_quality": 0.5, "signature": 2},
    "passenger": {"speed": 1, "sensor_quality": 1, "signature": 1},
    "reflectivity": 1, "sensor_constant": 1, "information": 0.35,
    "variant": {"release_locus": {"kind": "square"}}})");
  r = RunVigil({"marsupial", bad});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("variant.release_locus.kind"), std::string::npos) << r.err;

  WriteTextFile(bad, R"({"carrier": {"speed": 2, "sensor_quality": 0.5, "signature": 2}})");
  r = RunVigil({"marsupial", bad});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("carrier_start"), std::string::npos) << r.err;

  r = RunVigil({"marsupial", dir.File("missing.json")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("missing.json"), std::string::npos) << r.err;

  r = RunVigil({"marsupial", Scenario("a1"), "--starts", "-3"});
  EXPECT_EQ(r.exit_code, 2);
  r = RunVigil({"marsupial", Scenario("a1"), "--global", "annealing"});
  EXPECT_EQ(r.exit_code, 2);
}

}  // namespace
}  // namespace vigil::test
