// `vigil tours` as a user runs it.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "tests/support/test_support.h"

namespace vigil {
namespace {

TEST(ToursCli, ReportsBestTourAndWritesJsonAndBothPlots) {
  test::ScratchDir dir("tours");
  const auto r =
      test::RunVigil({"tours", test::SourcePath("sim/scenarios/fuel-two-prices.json"), "--json",
                      dir.File("out.json"), "--plot", dir.File("map.png"), "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("route: A -> B -> E -> C -> K -> A"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("cost rate 1.33333"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("E (price 2) 10; K (price 1) 20;"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(test::ReadTextFile(dir.File("out.json")));
  EXPECT_TRUE(j["success"].get<bool>());
  EXPECT_EQ(j["status"], "optimal");
  EXPECT_NEAR(j["best"]["cost_rate"].get<double>(), 4.0 / 3.0, 1e-9);
  EXPECT_NEAR(j["best"]["tour_time"].get<double>(), 30.0, 1e-9);
  EXPECT_NEAR(j["best"]["initial_fuel"].get<double>(), 12.0, 1e-9);
  EXPECT_EQ(j["tour_search"]["found"].get<int>(), 30);
  EXPECT_FALSE(j["cycle_wins"].get<bool>());
  EXPECT_TRUE(std::filesystem::file_size(dir.File("map.png")) > 1000);
  EXPECT_TRUE(std::filesystem::file_size(dir.File("map-timeline.png")) > 1000);
}

TEST(ToursCli, MaxToursCutsTheSearchAndSaysSo) {
  test::ScratchDir dir("tours");
  const auto r = test::RunVigil({"tours", test::SourcePath("sim/scenarios/fuel-two-prices.json"),
                                 "--max-tours", "2", "--json", dir.File("out.json"), "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("status: stopped: search cut after 2 tours"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(test::ReadTextFile(dir.File("out.json")));
  EXPECT_TRUE(j["tour_search"]["cut"].get<bool>());
  EXPECT_TRUE(j["success"].get<bool>());  // the best of the two found so far is reported
}

TEST(ToursCli, InfeasibleInstanceSaysWhy) {
  test::ScratchDir dir("tours");
  const std::string path = dir.File("far.json");
  test::WriteTextFile(path,
                      R"({"stationary":[{"id":1,"name":"A","position":{"x":0,"y":0},"deadline":30},
    {"id":2,"name":"remote","position":{"x":0,"y":15},"deadline":90}],
    "depots":[{"id":1,"position":{"x":0,"y":-1},"price":1}],
    "mobile":[{"id":1,"speed":1,"fuel_capacity":20,"consumption_rate":1}]})");
  const auto r = test::RunVigil({"tours", path, "--json", dir.File("out.json"), "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("infeasible: stationary[1] (remote) is 16 from the nearest depot"),
            std::string::npos)
      << r.out;
  const auto j = nlohmann::json::parse(test::ReadTextFile(dir.File("out.json")));
  EXPECT_FALSE(j["success"].get<bool>());
  EXPECT_EQ(j["status"], "infeasible");
}

TEST(ToursCli, BadInputExitsWithTwoNamingFileAndField) {
  test::ScratchDir dir("tours");
  const std::string path = dir.File("bad.json");
  test::WriteTextFile(path, R"({"stationary":[{"id":1,"position":{"x":0,"y":0},"deadline":30}],
    "depots":[{"id":1,"position":{"x":3,"y":4},"price":-1}],
    "mobile":[{"id":1,"speed":1,"fuel_capacity":20,"consumption_rate":1}]})");
  const auto r = test::RunVigil({"tours", path, "--json", dir.File("out.json")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(path + ": depots[0].price: expected a fuel price >= 0, got -1"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("out.json")));
  EXPECT_EQ(test::RunVigil({"tours", path, "--max-length", "x"}).exit_code, 2);
  EXPECT_EQ(test::RunVigil({"tours", dir.File("missing.json")}).exit_code, 2);
}

}  // namespace
}  // namespace vigil
