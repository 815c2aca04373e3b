// vigil view: what the page is given (MissionView), and the page itself in a real browser over a
// recording (the live view of a running set is tests/dds/view_live_test.cc).
#include <gtest/gtest.h>

#include <signal.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <set>
#include <thread>

#include "services/convert/runtime_convert.h"
#include "services/io/foxglove_scene.h"
#include "services/io/record_codec.h"
#include "services/io/recording.h"
#include "services/view/mission_view.h"
#include "tests/support/browser.h"
#include "tests/support/test_support.h"

namespace vigil::test {
namespace {

sim::Envelope At(std::uint64_t step, sim::Payload p) {
  sim::Envelope e;
  e.step = step, e.time = 0.1 * static_cast<double>(step), e.payload = std::move(p);
  return e;
}

TEST(MissionView, AFrameHoldsPositionsHeadingsSlackMissesAndTheEventLog) {
  const auto spec = convert::LoadMissionSpec(SourcePath("sim/scenarios/visitation-team.json"));
  view::MissionView v(spec);
  const auto map = v.Map();
  EXPECT_EQ(map["stationary"].size(), 6u);
  EXPECT_EQ(map["agents"].size(), 2u);
  EXPECT_EQ(map["base"]["x"], 50.0);
  sim::AgentState a;
  a.agent = 1, a.x = 50, a.y = 41, a.destination = 5;  // moved straight up from the base
  v.Add(At(3, a));
  sim::WorldState w;
  w.slack = {1, 2, 3, 4, 5, -0.5};
  v.Add(At(3, w));
  sim::MissionEvent miss;
  miss.kind = sim::EventKind::kDeadlineMissed, miss.node = 6, miss.time = 0.3;
  v.Add(At(3, miss));
  sim::MissionEvent lost;
  lost.kind = sim::EventKind::kParticipantLost, lost.text = "agent/2";
  v.Add(At(4, lost));
  const auto f = v.Frame();
  EXPECT_EQ(f["step"], 4u);
  const auto& agent1 = f["agents"][0];
  EXPECT_EQ(agent1["id"], 1u);
  EXPECT_EQ(agent1["y"], 41.0);
  EXPECT_NEAR(agent1["heading"].get<double>(), M_PI / 2, 1e-9);
  EXPECT_EQ(agent1["destination"], 5);
  EXPECT_EQ(f["stationary"][5]["slack"], -0.5);
  EXPECT_EQ(f["stationary"][5]["missed"], 1u);
  EXPECT_EQ(f["stationary"][0]["missed"], 0u);
  EXPECT_EQ(f["metrics"]["missed_deadlines"], 1u);
  ASSERT_EQ(f["events"].size(), 2u);
  EXPECT_EQ(f["events"][0]["kind"], "deadline missed");
  EXPECT_EQ(f["events"][1]["n"], 1u);
  EXPECT_EQ(f["lost"], nlohmann::json::array({"agent/2"}));
}

// The view's event log and the Foxglove log line of an MCAP export name a kind alike
// (sim::EventKindName): kMission is "mission" in both.
TEST(MissionView, EventKindsAreNamedAsInTheFoxgloveLog) {
  const auto spec = convert::LoadMissionSpec(SourcePath("sim/scenarios/visitation-team.json"));
  view::MissionView v(spec);
  const io::FoxgloveScene scene{pb::Scenario()};
  std::set<std::string> names;
  for (int k = 0; k <= static_cast<int>(sim::kLastEventKind); ++k) {
    sim::MissionEvent e;
    e.kind = static_cast<sim::EventKind>(k);
    v.Add(At(1, e));
    const std::string name = sim::EventKindName(e.kind);
    names.insert(name);
    EXPECT_EQ(v.Frame()["events"].back()["kind"], name) << k;
    pb::MissionEventPb pb_event;
    pb_event.set_kind(static_cast<std::uint32_t>(k));
    const auto log = nlohmann::json::parse(scene.LogJson(pb_event, "world", 0));
    EXPECT_EQ(log["message"].get<std::string>().rfind(name + ": agent 0", 0), 0u) << log["message"];
  }
  EXPECT_EQ(names.size(), static_cast<std::size_t>(sim::kLastEventKind) + 1) << "distinct names";
  EXPECT_STREQ(sim::EventKindName(sim::EventKind::kMission), "mission");
}

// One in-process run of the shipped pursuit-A2 for the tests below (kept for the whole binary).
const std::string& PursuitRecording() {
  static ScratchDir dir("view-pursuit");
  static const std::string vrec = [] {
    const auto run = RunVigil({"run", SourcePath("sim/scenarios/pursuit-A2.json"), "--in-process",
                               "--quiet", "--mission-time", "20", "--out", dir.File("run")});
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return dir.File("run/run.vrec");
  }();
  return vrec;
}

// The frame after each step of the pursuit recording, and the steps whose belief has paths.
struct PursuitFrames {
  std::vector<nlohmann::json> frames;  // index = step
  std::vector<std::uint64_t> with_paths;
  std::vector<int> beliefs;  // PursuitBelief samples of each step
};
PursuitFrames ReplayPursuit() {
  const auto spec = convert::LoadMissionSpec(SourcePath("sim/scenarios/pursuit-A2.json"));
  const auto rec = io::ReadRecording(PursuitRecording());
  view::MissionView v(spec);
  PursuitFrames out;
  for (std::size_t i = 0; i < rec.records.size(); ++i) {
    sim::Envelope e;
    EXPECT_TRUE(io::FromRecord(rec.records[i], &e));
    if (e.step >= out.beliefs.size()) out.beliefs.resize(e.step + 1, 0);
    if (e.topic() == sim::Topic::kPursuitBelief) {
      ++out.beliefs[e.step];
      EXPECT_EQ(e.source, "planner");
    }
    v.Add(e);
    if (i + 1 < rec.records.size() && rec.records[i + 1].step() == e.step) continue;
    out.frames.push_back(v.Frame());
    const auto& b = out.frames.back()["belief"];
    if (!b.is_null() && !b["paths"].empty()) out.with_paths.push_back(e.step);
  }
  return out;
}

TEST(MissionView, APursuitRecordingsFramesCarryTheAuthoritysPathBelief) {
  const auto spec = convert::LoadMissionSpec(SourcePath("sim/scenarios/pursuit-A2.json"));
  std::set<std::int64_t> ids = {0};
  for (const auto& st : spec.stationary) ids.insert(st.id);
  const PursuitFrames r = ReplayPursuit();
  ASSERT_GT(r.frames.size(), 100u);
  // One belief per step from the planner (the final Clock's step publishes nothing).
  ASSERT_EQ(r.beliefs.size(), r.frames.size());
  for (std::size_t step = 0; step + 1 < r.beliefs.size(); ++step)
    EXPECT_EQ(r.beliefs[step], 1) << "step " << step;
  EXPECT_LE(r.beliefs.back(), 1);
  EXPECT_TRUE(r.frames.back()["belief"].is_object());
  ASSERT_FALSE(r.with_paths.empty()) << "no decision with a detection in 20 s";
  for (const std::uint64_t step : r.with_paths) {
    const auto& b = r.frames[step]["belief"];
    ASSERT_LE(b["paths"].size(), sim::kBeliefPaths);
    EXPECT_GE(b["path_count"].get<std::uint64_t>(), b["paths"].size());
    EXPECT_GE(b["paths_time"].get<double>(), b["origin_time"].get<double>());
    EXPECT_EQ(b["node_mass"].size(), spec.stationary.size());
    double sum = 0.0, previous = 2.0;
    for (const auto& p : b["paths"]) {
      const double prob = p["probability"].get<double>();
      EXPECT_LE(prob, previous) << "most probable first at step " << step;
      previous = prob, sum += prob;
      ASSERT_FALSE(p["nodes"].empty());
      EXPECT_EQ(p["nodes"][0], b["origin_node"]);
      for (const auto& n : p["nodes"]) EXPECT_EQ(ids.count(n.get<std::int64_t>()), 1u) << n;
    }
    EXPECT_LE(sum, 1.0 + 1e-9);
    EXPECT_GT(sum, 0.0);
  }
  // A detection the page marks: some frame knows one, at a stationary agent.
  bool detection = false;
  for (const auto& f : r.frames) {
    const auto node = f["belief"].is_null() ? -1 : f["belief"]["detection_node"].get<int>();
    if (node <= 0) continue;
    detection = true;
    EXPECT_EQ(ids.count(node), 1u) << node;
  }
  EXPECT_TRUE(detection);
}

// Starts `vigil view ARGS` in the background; its pid, and its address once it printed it.
struct ViewProcess {
  int pid = -1;
  std::string url;
  ViewProcess(const ScratchDir& dir, const std::string& args) {
    const auto r = RunShell(test::VigilCli() + " view " + args + " > " + dir.File("view.log") +
                            " 2>&1 & echo $!");
    pid = std::stoi(r.out);
    for (int i = 0; i < 200 && url.empty(); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      url = ViewAddress(ReadTextFile(dir.File("view.log")));
    }
  }
  ~ViewProcess() {
    if (pid > 0) kill(pid, SIGTERM);
  }
};

/// Where the tests keep their screenshots (not removed with the scratch directories).
std::string ScreenshotPath(const std::string& name) {
  const std::string dir = test::BinaryDir() + "/view-screenshots";
  std::filesystem::create_directories(dir);
  return dir + "/" + name;
}

TEST(ViewPage, AReplayShowsEveryAgentAdvancesAndMarksAMissedDeadline) {
  ScratchDir dir("view-replay");
  // The shipped scenario with s1's deadline cut to 2 s: nobody reaches it in time.
  auto text = ReadTextFile(SourcePath("sim/scenarios/visitation-team.json"));
  const std::string s1 = "\"x\": 10, \"y\": 10}, \"deadline\": 40}";
  ASSERT_NE(text.find(s1), std::string::npos);
  text.replace(text.find(s1), s1.size(), "\"x\": 10, \"y\": 10}, \"deadline\": 2}");
  WriteTextFile(dir.File("short.json"), text);
  const auto run = RunVigil({"run", dir.File("short.json"), "--in-process", "--quiet",
                             "--mission-time", "60", "--out", dir.File("run")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  ViewProcess view(dir, dir.File("run/run.vrec") + " --port 0");
  ASSERT_FALSE(view.url.empty()) << ReadTextFile(dir.File("view.log"));

  const auto first = PageDom(view.url, 1000);
  ASSERT_NE(first.find("id=\"map\""), std::string::npos) << "no page: is chromium installed?";
  EXPECT_EQ(Count(first, "class=\"agent\""), 2);
  EXPECT_EQ(Count(first, "class=\"node stationary "), 6);
  EXPECT_EQ(Count(first, "class=\"slack-row"), 6);
  EXPECT_NE(first.find(">replay<"), std::string::npos);
  const double step1 = Shown(first, "step");
  EXPECT_GT(step1, 0);
  EXPECT_EQ(Shown(first, "steps"), 600);
  const double step2 = Shown(PageDom(view.url, 1000), "step");
  EXPECT_GT(step2, step1) << "the replay does not advance";

  // Seek to the end: s1's deadline was missed, and the page says so.
  const auto seek = RunShell("curl -sf -d '' '" + view.url + "control?action=seek&value=600'");
  ASSERT_EQ(seek.exit_code, 0) << "the seek was refused";
  EXPECT_EQ(nlohmann::json::parse(seek.out)["step"], 600) << seek.out;
  const auto end = PageDom(view.url, 500);
  EXPECT_EQ(Shown(end, "step"), 600);
  EXPECT_EQ(Count(end, "class=\"slack-row missed\""), 1) << "s1 is not marked missed";
  EXPECT_NE(end.find("deadline missed"), std::string::npos);
  EXPECT_TRUE(PageScreenshot(view.url, ScreenshotPath("replay-visitation.png")));
}

TEST(ViewPage, APursuitReplayDrawsTheAuthoritysBeliefPaths) {
  const PursuitFrames r = ReplayPursuit();
  ASSERT_FALSE(r.with_paths.empty());
  const std::uint64_t step = r.with_paths.front();
  const auto& b = r.frames[step]["belief"];
  ScratchDir dir("view-belief");
  ViewProcess view(dir, PursuitRecording() + " --port 0");
  ASSERT_FALSE(view.url.empty()) << ReadTextFile(dir.File("view.log"));
  for (const char* action : {"pause", "seek"}) {
    const auto c = RunShell("curl -sf -d '' '" + view.url + "control?action=" + action +
                            "&value=" + std::to_string(step) + "'");
    ASSERT_EQ(c.exit_code, 0) << action << " was refused";
  }
  const auto dom = PageDom(view.url, 1000);
  ASSERT_NE(dom.find("id=\"map\""), std::string::npos) << "no page: is chromium installed?";
  EXPECT_EQ(Shown(dom, "step"), static_cast<double>(step));
  EXPECT_EQ(Count(dom, "class=\"belief-path\""), static_cast<int>(b["paths"].size()));
  EXPECT_EQ(Count(dom, "class=\"belief-path-row\""), static_cast<int>(b["paths"].size()));
  const std::string legend =
      "id=\"belief-legend\">belief: " + std::to_string(b["path_count"].get<std::uint64_t>()) +
      " paths";
  EXPECT_NE(dom.find(legend), std::string::npos) << legend << " not in the page";
  if (b["detection_node"].get<int>() >= 0) {
    EXPECT_NE(dom.find("detection at node " + std::to_string(b["detection_node"].get<int>())),
              std::string::npos);
    EXPECT_EQ(Count(dom, "class=\"belief-detection\""), 1);
  }
  EXPECT_GT(Count(dom, "class=\"belief-mass\""), 0);
  EXPECT_TRUE(PageScreenshot(view.url, ScreenshotPath("replay-pursuit-belief.png")));
}

TEST(ViewPage, BadInputIsRefusedNamingIt) {
  auto r = RunVigil({"view", "/nonexistent/run.vrec"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/nonexistent/run.vrec"), std::string::npos) << r.err;
  r = RunVigil({"view"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("give either a recording (RUN.vrec) or --domain N"), std::string::npos);
  r = RunVigil({"view", "--domain", "3", "--port", "70000"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--port: expected 0..65535"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace vigil::test
