// `vigil place` as a user runs it: the seed's example data, scenario output, bad input, the study.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "scenario.pb.h"
#include "services/convert/pursuit_convert.h"
#include "services/io/json_message.h"
#include "services/io/recording.h"
#include "tests/support/test_support.h"

namespace vigil {
namespace {

using test::RunVigil;

nlohmann::json ReadJson(const std::string& path) {
  return nlohmann::json::parse(test::ReadTextFile(path));
}

std::vector<std::string> Locations(const nlohmann::json& scheme) {
  std::vector<std::string> out;
  for (const auto& p : scheme["placement"]) out.push_back(p["location"]);
  return out;
}

TEST(PlaceCli, Figure42AllSchemes) {
  test::ScratchDir dir("place");
  const auto r = RunVigil({"place", test::SourcePath("sim/scenarios/placement-fig4-2.json"),
                           "--objective", "all", "--estimator", "map", "--json", dir.File("r.json"),
                           "--plot", dir.File("p.png")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = ReadJson(dir.File("r.json"));
  EXPECT_TRUE(j["success"]);
  ASSERT_EQ(j["schemes"].size(), 3u);
  for (const auto& s : j["schemes"]) EXPECT_EQ(s["status"], "optimal");
  // The seed (§4.6, Fig. 4.2): Fisher and misclassification placements cover the same locations
  // (the seed: similar; here the misclassification optima tie and the tie-break by information
  // makes them identical, docs/seed-notes.md), and the agents sit on nodes.
  const auto f = Locations(j["schemes"][0]), m = Locations(j["schemes"][1]);
  EXPECT_GT(j["schemes"][1]["tie_count"].get<int>(), 1);
  EXPECT_EQ(std::set<std::string>(f.begin(), f.end()), std::set<std::string>(m.begin(), m.end()));
  for (const auto& l : f) EXPECT_EQ(l.rfind("node", 0), 0u) << l;
  EXPECT_GT(test::ReadTextFile(dir.File("p.png")).size(), 1000u);
  EXPECT_NE(r.out.find("deadline"), std::string::npos);
}

TEST(PlaceCli, WritesAMissionFromATemplateThatTheRuntimeFlies) {
  test::ScratchDir dir("place-template");
  const auto r = RunVigil({"place", test::SourcePath("sim/scenarios/placement-fig4-3.json"),
                           "--objective", "penalty", "--write-scenario", dir.File("s.json"),
                           "--template", test::SourcePath("sim/scenarios/visitation-team.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  pb::Scenario s, tmpl;
  io::LoadJsonMessage(dir.File("s.json"), &s);
  io::LoadJsonMessage(test::SourcePath("sim/scenarios/visitation-team.json"), &tmpl);
  EXPECT_EQ(s.mobile_size(), tmpl.mobile_size());  // the template's team and base
  EXPECT_EQ(s.depots_size(), tmpl.depots_size());
  EXPECT_EQ(s.runtime().mission(), tmpl.runtime().mission());
  int sensors = 0;
  for (const auto& st : s.stationary()) sensors += !st.junction();
  EXPECT_EQ(sensors, 3);  // the placement's three sensors, not the template's six
  // The runtime flies it and visits the placed sensors only (junctions are not visited).
  const auto run = RunVigil({"run", dir.File("s.json"), "--in-process", "--quiet", "--mission-time",
                             "50", "--out", dir.File("run"), "--json", dir.File("run.json")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = nlohmann::json::parse(test::ReadTextFile(dir.File("run.json")));
  EXPECT_EQ(j["stationary"].size(), 3u);
  EXPECT_EQ(j["missed_deadlines"], 0);
  // A template whose mission the runtime refuses (here a step of 0) is refused naming both
  // files, and nothing is written.
  pb::Scenario broken = tmpl;
  broken.mutable_runtime()->set_step(0);
  test::WriteTextFile(dir.File("broken.json"), io::ToJson(broken));
  const auto bad = RunVigil({"place", test::SourcePath("sim/scenarios/placement-fig4-3.json"),
                             "--objective", "penalty", "--write-scenario", dir.File("p.json"),
                             "--template", dir.File("broken.json")});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("broken.json"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("runtime.step"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::ifstream(dir.File("p.json")).good());
}

// Placement feeds pursuit: the placement's graph becomes the road network (uncovered nodes are
// junctions: the intruder drives through them, nobody senses or visits them) and its chain the
// intruder's model; `vigil sweep` and the runtime both fly the result.
TEST(PlaceCli, WritesAPursuitMissionWhoseIntruderDrivesThroughJunctions) {
  test::ScratchDir dir("place-pursuit");
  const auto r = RunVigil({"place", test::SourcePath("sim/scenarios/placement-fig4-3.json"),
                           "--objective", "penalty", "--write-scenario", dir.File("s.json"),
                           "--template", test::SourcePath("sim/scenarios/pursuit-A2.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto ps = convert::LoadPursuitScenario(dir.File("s.json"));
  EXPECT_EQ(ps.problem.roads.stationary_count(), 3);  // the sensors at node 5 and two midpoints
  EXPECT_EQ(ps.problem.roads.junction_count(), 4);    // nodes 1-4 hold no sensor
  pb::Scenario s;
  io::LoadJsonMessage(dir.File("s.json"), &s);
  std::set<std::uint32_t> junctions;
  for (const auto& st : s.stationary())
    if (st.junction()) junctions.insert(st.id());
  // The chain's rows: from node 1 the intruder takes 1->2 with p = 0.17, as P (4.68) says.
  const auto& roads = ps.problem.roads;
  EXPECT_NEAR(ps.problem.intruder.Transition(roads, roads.base() + 1, roads.base() + 2), 0.17,
              1e-12);

  const auto sweep = RunVigil({"sweep", dir.File("s.json"), "--depths", "0.3", "--costs", "900:1",
                               "--runs", "4", "--out", dir.File("sweep")});
  EXPECT_EQ(sweep.exit_code, 0) << sweep.err;
  const auto run = RunVigil({"run", dir.File("s.json"), "--in-process", "--quiet", "--mission-time",
                             "100", "--out", dir.File("run"), "--json", dir.File("run.json")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_GT(ReadJson(dir.File("run.json"))["intruders"], 0);
  std::size_t junction_passes = 0;
  for (const auto& rec : io::ReadRecording(dir.File("run/run.vrec")).records) {
    if (rec.has_mission_event()) {
      const auto& ev = rec.mission_event();
      const bool at_junction = junctions.count(static_cast<std::uint32_t>(ev.node())) > 0;
      if (ev.text() == "intruder pass" && at_junction) ++junction_passes;
      if (ev.text() == "intruder captured") {
        EXPECT_FALSE(at_junction) << "nobody is at a junction";
      }
    }
    if (rec.has_sensor_report()) {
      EXPECT_FALSE(junctions.count(rec.sensor_report().stationary()));
    }
    if (rec.has_agent_command()) {
      EXPECT_FALSE(junctions.count(static_cast<std::uint32_t>(rec.agent_command().destination())));
    }
  }
  EXPECT_GT(junction_passes, 0u) << "intruders drive through the junctions";
}

TEST(PlaceCli, WritesAScenarioWithDeadlines) {
  test::ScratchDir dir("place");
  const auto r =
      RunVigil({"place", test::SourcePath("sim/scenarios/placement-fig4-3.json"), "--objective",
                "penalty", "--estimator", "mle", "--agents", "50.68,32.81,75.35",
                "--write-scenario", dir.File("s.json"), "--json", dir.File("r.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  pb::Scenario s;
  io::LoadJsonMessage(dir.File("s.json"), &s);
  const auto j = ReadJson(dir.File("r.json"));
  const auto& deadlines = j["schemes"][0]["deadlines"];
  int sensors = 0, junctions = 0;
  std::set<std::uint32_t> ids;
  for (const auto& st : s.stationary()) {
    ids.insert(st.id());
    if (st.junction()) {
      ++junctions;
      EXPECT_EQ(st.deadline(), 0.0);
    } else {
      ++sensors;
      EXPECT_GT(st.deadline(), 0.0);
    }
  }
  EXPECT_EQ(sensors, static_cast<int>(deadlines.size()));
  EXPECT_EQ(ids.size(), static_cast<std::size_t>(s.stationary_size()));
  int edge_sensors = 0;
  for (const auto& d : deadlines)
    edge_sensors += d["location"].get<std::string>().rfind("edge", 0) == 0;
  EXPECT_EQ(s.stationary_size(), 5 + edge_sensors);
  EXPECT_EQ(s.roads_size(), 20 + edge_sensors);  // a covered edge is split at its midpoint
  for (const auto& road : s.roads()) {
    EXPECT_TRUE(ids.count(road.from()) && ids.count(road.to()));
    EXPECT_GT(road.length(), 0.0);
  }
}

TEST(PlaceCli, SolversAgreeOnTheExampleAndNeverBeatExhaustive) {
  test::ScratchDir dir("place");
  double exhaustive = 0;
  for (const std::string solver : {"exhaustive", "greedy", "kopt"}) {
    const auto r = RunVigil({"place", test::SourcePath("sim/scenarios/placement-fig4-2.json"),
                             "--objective", "misclassification", "--estimator", "map", "--solver",
                             solver, "--json", dir.File(solver + ".json")});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const double v = ReadJson(dir.File(solver + ".json"))["schemes"][0]["value"];
    if (solver == "exhaustive") exhaustive = v;
    EXPECT_GE(v, exhaustive - 1e-12) << solver;
  }
}

TEST(PlaceCli, BadInputNamesFileAndField) {
  test::ScratchDir dir("place");
  const std::string bad_rows = dir.File("rows.json");
  test::WriteTextFile(bad_rows, R"({"nodes": [{"id": 1}, {"id": 2}],
    "edges": [{"from": 1, "to": 2, "probability": 0.5, "length": 3},
              {"from": 2, "to": 1, "probability": 1, "length": 3}],
    "object": {"mean": 5, "variance": 1}, "agentVariances": [1]})");
  auto r = RunVigil({"place", bad_rows});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(bad_rows), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("nodes[0]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("summing to 1"), std::string::npos) << r.err;

  r = RunVigil({"place", bad_rows, "--agents", "1,-2"});
  EXPECT_EQ(r.exit_code, 2);

  const std::string unknown = dir.File("unknown.json");
  test::WriteTextFile(unknown, R"({"nodes": [], "colour": 3})");
  r = RunVigil({"place", unknown});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("colour"), std::string::npos) << r.err;

  const std::string dangling = dir.File("dangling.json");
  test::WriteTextFile(dangling, R"({"nodes": [{"id": 1}, {"id": 2}],
    "edges": [{"from": 1, "to": 7, "probability": 1, "length": 3}], "agentVariances": [1]})");
  r = RunVigil({"place", dangling});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("edges[0].to"), std::string::npos) << r.err;

  const std::string map_no_var = dir.File("novar.json");
  test::WriteTextFile(map_no_var, R"({"nodes": [{"id": 1}, {"id": 2}],
    "edges": [{"from": 1, "to": 2, "probability": 1, "length": 3},
              {"from": 2, "to": 1, "probability": 1, "length": 3}],
    "object": {"mean": 5}, "agentVariances": [1]})");
  r = RunVigil({"place", map_no_var, "--estimator", "map"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("object.variance"), std::string::npos) << r.err;
  EXPECT_EQ(RunVigil({"place", map_no_var}).exit_code, 0);  // the MLE does not need σ_w²

  EXPECT_EQ(RunVigil({"place", dir.File("missing.json")}).exit_code, 2);
  EXPECT_EQ(RunVigil({"place", map_no_var, "--objective", "entropy"}).exit_code, 2);
  r = RunVigil(
      {"place", map_no_var, "--write-scenario", dir.File("never.json"), "--objective", "all"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(std::ifstream(dir.File("never.json")).good());
}

TEST(PlaceCli, StudyIsIndependentOfJobsAndShowsTheorem444) {
  test::ScratchDir dir("place");
  nlohmann::json rows[2];
  for (int jobs : {1, 2}) {
    const std::string out = dir.File("study" + std::to_string(jobs) + ".json");
    const auto r = RunVigil({"place", "study", "--nodes", "3", "--agents", "1,2", "--estimator",
                             "both", "--runs", "150", "--jobs", std::to_string(jobs),
                             "--walk-steps", "100", "--quiet", "--json", out});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("Table 4.3"), std::string::npos);
    rows[jobs - 1] = ReadJson(out)["rows"];
  }
  ASSERT_EQ(rows[0].size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(rows[0][k]["all"], rows[1][k]["all"]);
    EXPECT_EQ(rows[0][k]["pairs"], rows[1][k]["pairs"]);
    EXPECT_EQ(rows[0][k]["minimum"], rows[1][k]["minimum"]);
    if (rows[0][k]["agents"] == 1) {
      EXPECT_EQ(rows[0][k]["pairs"]["fisher_misclassification"]["identical"]["count"], 150);
    }
  }
  EXPECT_EQ(RunVigil({"place", "study", "--nodes", "9"}).exit_code, 2);
  EXPECT_EQ(RunVigil({"place", "study", "--runs", "0"}).exit_code, 2);
}

}  // namespace
}  // namespace vigil
