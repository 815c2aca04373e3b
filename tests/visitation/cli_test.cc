// `vigil visit` through the real executable: outcomes on the shipped scenarios, --json/--csv/--plot
// content, and bad input (exit code 2, the file and the field named, nothing written).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "tests/support/test_support.h"

namespace vigil {
namespace {

std::string Scenario(const std::string& name) {
  return test::SourcePath("sim/scenarios/visitation-" + name + ".json");
}

nlohmann::json RunJson(const std::vector<std::string>& args, test::ScratchDir& dir) {
  std::vector<std::string> a = args;
  a.push_back("--json");
  a.push_back(dir.File("r.json"));
  const auto r = test::RunVigil(a);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return nlohmann::json::parse(test::ReadTextFile(dir.File("r.json")));
}

TEST(VisitCli, ExampleAEarliestDeadlineJsonReportsTheFailure) {
  test::ScratchDir dir;
  const auto j = RunJson({"visit", Scenario("A"), "--heuristic", "edf"}, dir);
  EXPECT_FALSE(j["success"].get<bool>());
  EXPECT_EQ(j["failure_step"].get<int>(), 7);
  EXPECT_EQ(j["failure_object"].get<int>(), 1);
  EXPECT_GT(j["failure_time"].get<double>(), 0.0);
  EXPECT_TRUE(j["period"].is_null());
  EXPECT_EQ(j["solver"], "edf");
}

TEST(VisitCli, ExampleAMaxMinTwoStepJsonReportsThePeriod) {
  test::ScratchDir dir;
  const auto j = RunJson({"visit", Scenario("A"), "--heuristic", "mm2", "--csv", dir.File("t.csv"),
                          "--plot", dir.File("s.png")},
                         dir);
  EXPECT_TRUE(j["success"].get<bool>());
  EXPECT_TRUE(j["proven_forever"].get<bool>());
  EXPECT_TRUE(j["failure_step"].is_null());
  ASSERT_TRUE(j["period"].is_object());
  EXPECT_EQ(j["period"]["steps"].get<int>(), static_cast<int>(j["cycle"].size()));
  EXPECT_GT(j["period"]["time"].get<double>(), 0.0);
  EXPECT_GT(j["margin"].get<double>(), 0.0);
  EXPECT_EQ(j["visit_rates"].size(), 3u);
  // The trace: a header naming every object's slack, a start row, then one row per step.
  const std::string csv = test::ReadTextFile(dir.File("t.csv"));
  EXPECT_EQ(
      csv.rfind("step,time,time_scaled,event,object,arrival_slack,slack_1,slack_2,slack_3\n", 0),
      0u);
  EXPECT_NE(csv.find("\n0,0,0,start,1,,18.465,21.748,40.111\n"), std::string::npos);
  const auto rows = static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n'));
  EXPECT_EQ(rows, j["steps"].get<std::size_t>() + 2);
  EXPECT_EQ(test::ReadTextFile(dir.File("s.png")).substr(1, 3), "PNG");
}

TEST(VisitCli, ExactSearchPrintsAFeasibleCycle) {
  test::ScratchDir dir;
  const auto j = RunJson({"visit", Scenario("B"), "--exact"}, dir);
  EXPECT_TRUE(j["success"].get<bool>());
  EXPECT_EQ(j["status"], "optimal");
  EXPECT_EQ(j["cycle"].back().get<int>(), 1);  // a closed walk from the start object
  EXPECT_GE(j["margin"].get<double>(), 0.0);
  const auto r = test::RunVigil({"visit", Scenario("B"), "--exact"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("outcome: SUCCESS"), std::string::npos);
  EXPECT_NE(r.out.find("cycle: "), std::string::npos);
}

TEST(VisitCli, ExactSearchProvesInfeasibility) {
  // Object 3 lies 100 away at speed 1 with a deadline of 50: no visit sequence can serve it.
  test::ScratchDir dir;
  test::WriteTextFile(dir.File("far.json"), R"({"stationary": [
      {"id": 1, "position": {"x": 0, "y": 0}, "deadline": 50},
      {"id": 2, "position": {"x": 10, "y": 0}, "deadline": 50},
      {"id": 3, "position": {"x": 0, "y": 100}, "deadline": 50}],
      "mobile": [{"id": 1, "speed": 1}]})");
  const auto j = RunJson({"visit", dir.File("far.json"), "--exact"}, dir);
  EXPECT_FALSE(j["success"].get<bool>());
  EXPECT_EQ(j["status"], "infeasible");
  EXPECT_TRUE(j["cycle"].empty());
  // Every heuristic then fails too.
  const auto h = RunJson({"visit", dir.File("far.json"), "--heuristic", "mm3"}, dir);
  EXPECT_FALSE(h["success"].get<bool>());
  EXPECT_FALSE(h["failure_step"].is_null());
}

TEST(VisitCli, HumanOutputNamesOutcomeAndPeriod) {
  const auto r = test::RunVigil({"visit", Scenario("C"), "--heuristic", "ms1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("outcome: SUCCESS"), std::string::npos);
  EXPECT_NE(r.out.find("period: 4 steps"), std::string::npos);
  EXPECT_NE(r.out.find("visit rates"), std::string::npos);
}

struct BadCase {
  const char* what;
  std::string json;
  const char* field;
};

std::string Objects(const std::string& second, const std::string& mobile) {
  return R"({"stationary": [{"id": 1, "position": {"x": 0, "y": 0}, "deadline": 10}, )" + second +
         R"(], "mobile": [)" + mobile + "]}";
}

TEST(VisitCli, BadScenariosExitTwoNamingFileAndField) {
  const std::string ok2 = R"({"id": 2, "position": {"x": 3, "y": 4}, "deadline": 12})";
  const std::string agent = R"({"id": 1, "speed": 2})";
  const std::vector<BadCase> cases = {
      {"unknown field", Objects(ok2, R"({"id": 1, "speed": 2, "sped": 3})"), "sped"},
      {"wrong type",
       Objects(R"({"id": 2, "position": {"x": 3, "y": 4}, "deadline": "soon"})", agent),
       "deadline"},
      {"zero deadline", Objects(R"({"id": 2, "position": {"x": 3, "y": 4}, "deadline": 0})", agent),
       "stationary[1].deadline"},
      {"negative deadline",
       Objects(R"({"id": 2, "position": {"x": 3, "y": 4}, "deadline": -1})", agent),
       "stationary[1].deadline"},
      {"duplicate id", Objects(R"({"id": 1, "position": {"x": 3, "y": 4}, "deadline": 5})", agent),
       "stationary[1].id"},
      {"one object",
       R"({"stationary": [{"id": 1, "deadline": 3}], "mobile": [{"id": 1, "speed": 2}]})",
       "stationary"},
      {"zero speed", Objects(ok2, R"({"id": 1, "speed": 0})"), "mobile[0].speed"},
      {"negative speed", Objects(ok2, R"({"id": 1, "speed": -4})"), "mobile[0].speed"},
      {"no agent", Objects(ok2, ""), "mobile"},
      {"unknown start", Objects(ok2, R"({"id": 1, "speed": 2, "start_stationary": 7})"),
       "mobile[0].start_stationary"},
      {"bad heuristic",
       Objects(ok2, agent).substr(0, Objects(ok2, agent).size() - 1) +
           R"(, "visitation": {"heuristic": "mm0"}})",
       "visitation.heuristic"},
      {"malformed", "{\"stationary\": [", ""},
  };
  test::ScratchDir dir;
  for (const auto& c : cases) {
    const std::string path = dir.File("bad.json");
    test::WriteTextFile(path, c.json);
    const auto r =
        test::RunVigil({"visit", path, "--json", dir.File("out.json"), "--csv", dir.File("t.csv")});
    EXPECT_EQ(r.exit_code, 2) << c.what << ": " << r.err;
    EXPECT_NE(r.err.find(path), std::string::npos) << c.what << ": " << r.err;
    EXPECT_NE(r.err.find(c.field), std::string::npos) << c.what << ": " << r.err;
    // Every message says what was expected (an unknown field: that it is not in the schema).
    EXPECT_TRUE(r.err.find("expected") != std::string::npos ||
                r.err.find("not in the schema") != std::string::npos)
        << c.what << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.File("out.json"))) << c.what;
    EXPECT_FALSE(std::filesystem::exists(dir.File("t.csv"))) << c.what;
  }
}

TEST(VisitCli, BadCommandLinesExitTwo) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"visit", Scenario("A"), "--heuristic", "mm"},
        std::vector<std::string>{"visit", Scenario("A"), "--horizon", "-5"},
        std::vector<std::string>{"visit", Scenario("A"), "--horizon", "soon"},
        std::vector<std::string>{"visit", Scenario("A"), "--bogus"},
        std::vector<std::string>{"visit", test::SourcePath("sim/scenarios/does-not-exist.json")},
        std::vector<std::string>{"visit"}}) {
    const auto r = test::RunVigil(args);
    EXPECT_EQ(r.exit_code, 2) << args.back() << ": " << r.err;
    EXPECT_FALSE(r.err.empty());
  }
}

}  // namespace
}  // namespace vigil
