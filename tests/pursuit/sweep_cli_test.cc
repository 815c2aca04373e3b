// `vigil sweep`, `vigil sweep merge` and `vigil sweep replay`, run as a user runs them.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/support/test_support.h"

namespace vigil {
namespace {

const std::string kA2 = test::SourcePath("sim/scenarios/pursuit-A2.json");

// runs.csv without the planner-timing columns (wall-clock, the only non-deterministic ones).
std::string Deterministic(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) f.push_back(cell);
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (i >= 16 && i <= 18) continue;
      out += f[i] + ",";
    }
    out += "\n";
  }
  return out;
}

std::vector<std::string> SweepArgs(const std::string& out) {
  return {"sweep", kA2,      "--depths", "0.3,0.6", "--costs", "900:1,1:30", "--runs",
          "5",     "--seed", "9",        "--out",   out,       "--quiet"};
}

TEST(SweepCli, ResultsDoNotDependOnJobsOrShards) {
  test::ScratchDir dir("sweep");
  auto args = SweepArgs(dir.File("one"));
  args.insert(args.end(), {"--jobs", "1", "--json", dir.File("one.json")});
  const auto one = test::RunVigil(args);
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const auto doc = nlohmann::json::parse(test::ReadTextFile(dir.File("one.json")));
  EXPECT_TRUE(doc["success"].get<bool>());
  EXPECT_EQ(doc["runs"].get<int>(), 20);
  EXPECT_EQ(doc["points"].size(), 4u);
  const std::string reference = Deterministic(test::ReadTextFile(dir.File("one/runs.csv")));

  auto two = SweepArgs(dir.File("two"));
  two.insert(two.end(), {"--jobs", "2"});
  ASSERT_EQ(test::RunVigil(two).exit_code, 0);
  EXPECT_EQ(Deterministic(test::ReadTextFile(dir.File("two/runs.csv"))), reference);

  std::vector<std::string> shards;
  for (int k = 1; k <= 3; ++k) {
    auto a = SweepArgs(dir.File("s" + std::to_string(k)));
    a.insert(a.end(), {"--jobs", "1", "--shard", std::to_string(k) + "/3"});
    ASSERT_EQ(test::RunVigil(a).exit_code, 0);
    shards.push_back(dir.File("s" + std::to_string(k) + "/runs.csv"));
  }
  const auto merged = test::RunVigil(
      {"sweep", "merge", "--out", dir.File("merged"), shards[2], shards[0], shards[1]});
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  EXPECT_EQ(Deterministic(test::ReadTextFile(dir.File("merged/runs.csv"))), reference);
  EXPECT_EQ(test::ReadTextFile(dir.File("merged/summary.csv")),
            test::ReadTextFile(dir.File("one/summary.csv")));
  // The same shard twice is refused.
  EXPECT_EQ(
      test::RunVigil({"sweep", "merge", "--out", dir.File("bad"), shards[0], shards[0]}).exit_code,
      2);
}

TEST(SweepCli, ReplayReproducesARunFromItsSeed) {
  test::ScratchDir dir("replay");
  ASSERT_EQ(test::RunVigil(SweepArgs(dir.File("s"))).exit_code, 0);
  std::istringstream in(test::ReadTextFile(dir.File("s/runs.csv")));
  std::string line;
  std::getline(in, line);
  for (int row = 0; row < 7; ++row) std::getline(in, line);  // some run in the middle
  std::vector<std::string> f;
  std::stringstream ls(line);
  std::string cell;
  while (std::getline(ls, cell, ',')) f.push_back(cell);
  ASSERT_EQ(f.size(), 20u);
  const auto r = test::RunVigil({"sweep", "replay", kA2, "--depth", f[2], "--beta", f[3], "--gamma",
                                 f[4], "--seed", f[6], "--json", dir.File("r.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(test::ReadTextFile(dir.File("r.json")));
  EXPECT_EQ(doc["intruders"].get<int>(), std::stoi(f[7]));
  EXPECT_EQ(doc["captured"].get<int>(), std::stoi(f[8]));
  EXPECT_EQ(doc["lost"].get<int>(), std::stoi(f[9]));
  EXPECT_NEAR(doc["missed_deadline_integral"].get<double>(), std::stod(f[11]), 1e-6);
  EXPECT_EQ(doc["idleness"].size(), 9u);
}

// --runtime flies each mission on the runtime's components: a row is `vigil run` of the scenario
// with that row's seed, depth and costs, in the same variant.
TEST(SweepCli, OnTheRuntimeARowIsTheInProcessRunOfItsSeed) {
  test::ScratchDir dir("sweep-runtime");
  const auto r = test::RunVigil({"sweep", kA2, "--depths", "1.5", "--costs", "900:1", "--runs", "3",
                                 "--runtime", "decentralized", "--out", dir.File("s"), "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream in(test::ReadTextFile(dir.File("s/runs.csv")));
  std::string line;
  std::getline(in, line);
  for (int row = 0; row < 2; ++row) std::getline(in, line);  // the second run
  std::vector<std::string> f;
  std::stringstream ls(line);
  std::string cell;
  while (std::getline(ls, cell, ',')) f.push_back(cell);
  ASSERT_EQ(f.size(), 20u);
  EXPECT_EQ(f[1], "action@decentralized");
  auto sc = nlohmann::json::parse(test::ReadTextFile(kA2));
  sc["seed"] = std::stoull(f[6]);
  sc["pursuit"]["search_depth"] = 1.5;
  sc["pursuit"]["beta"] = 900;
  sc["pursuit"]["gamma"] = 1;
  test::WriteTextFile(dir.File("one.json"), sc.dump(1));
  const auto one =
      test::RunVigil({"run", dir.File("one.json"), "--in-process", "--variant", "decentralized",
                      "--out", dir.File("run"), "--json", dir.File("run.json"), "--quiet"});
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const auto doc = nlohmann::json::parse(test::ReadTextFile(dir.File("run.json")));
  EXPECT_EQ(doc["intruders"].get<int>(), std::stoi(f[7]));
  EXPECT_EQ(doc["captured"].get<int>(), std::stoi(f[8]));
  EXPECT_NEAR(doc["capture_index"].get<double>(), std::stod(f[10]), 1e-12);
  EXPECT_EQ(
      test::RunVigil({"sweep", kA2, "--depths", "1", "--runtime", "both", "--out", dir.File("bad")})
          .exit_code,
      2);
}

TEST(SweepCli, BadInputExitsTwoAndNamesTheProblem) {
  test::ScratchDir dir("bad");
  const auto missing =
      test::RunVigil({"sweep", dir.File("nope.json"), "--depths", "1", "--out", dir.File("o")});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("nope.json"), std::string::npos) << missing.err;

  std::string text = test::ReadTextFile(kA2);
  const auto pos = text.find("\"intruder_speed_sd\": 1.57");
  ASSERT_NE(pos, std::string::npos);
  text.replace(pos, std::string("\"intruder_speed_sd\": 1.57").size(), "\"intruder_speed_sd\": -1");
  test::WriteTextFile(dir.File("bad.json"), text);
  const auto bad = test::RunVigil(
      {"sweep", dir.File("bad.json"), "--depths", "1", "--out", dir.File("o2"), "--quiet"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("bad.json: pursuit.intruder_speed_sd: expected a number > 0"),
            std::string::npos)
      << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("o2/runs.csv")));

  EXPECT_EQ(test::RunVigil({"sweep", kA2, "--depths", "0,1", "--out", dir.File("o3")}).exit_code,
            2);
  EXPECT_EQ(
      test::RunVigil({"sweep", kA2, "--depths", "1", "--shard", "4/3", "--out", dir.File("o4")})
          .exit_code,
      2);
  EXPECT_EQ(
      test::RunVigil({"sweep", kA2, "--depths", "1", "--costs", "1-2", "--out", dir.File("o5")})
          .exit_code,
      2);
  EXPECT_EQ(test::RunVigil(
                {"sweep", kA2, "--depths", "1", "--planner", "greedy", "--out", dir.File("o6")})
                .exit_code,
            2);
  test::WriteTextFile(dir.File("junk.csv"), "not,a,sweep\n");
  EXPECT_EQ(
      test::RunVigil({"sweep", "merge", "--out", dir.File("m"), dir.File("junk.csv")}).exit_code,
      2);
}

}  // namespace
}  // namespace vigil
