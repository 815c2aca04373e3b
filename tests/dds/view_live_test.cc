// vigil view on a running set (vigil launch --view PORT): a real browser (headless Chromium) reads
// the live page through its DOM, and a set with a viewer records what one process records.
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <thread>

#include "tests/dds/set_support.h"
#include "tests/support/browser.h"
#include "tests/support/test_support.h"

namespace vigil::test {
namespace {

int ViewPort(int domain) { return 20000 + domain * 10 + static_cast<int>(getpid() % 10); }

// Waits until the page serves frames of the set (the viewer joined and read its MissionConfig).
bool WaitForFrames(const std::string& url, int seconds) {
  for (int i = 0; i < seconds * 5; ++i) {
    if (RunShell("curl -sf '" + url + "frame.json' | grep -q '\"step\"'").exit_code == 0)
      return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return false;
}

// Waits until the page's frame is of step 2 or later: the set runs (the viewer serves frames from
// its MissionConfig on, before the members have matched and the world has sent Clock 0).
bool WaitForSteps(const std::string& url, int seconds) {
  for (int i = 0; i < seconds * 5; ++i) {
    if (RunShell("curl -sf '" + url + "frame.json' | grep -qE '\"step\":([2-9]|[1-9][0-9]+)'")
            .exit_code == 0)
      return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return false;
}

std::string ScreenshotPath(const std::string& name) {
  const std::string dir = test::BinaryDir() + "/view-screenshots";
  std::filesystem::create_directories(dir);
  return dir + "/" + name;
}

struct LiveCase {
  std::string scenario;
  int domain;
  int agents, stationary;
  std::string shot;
};
void PrintTo(const LiveCase& c, std::ostream* os) { *os << c.scenario; }

class ViewLive : public ::testing::TestWithParam<LiveCase> {};

// Free-running at 15 steps/s, so that the set still runs while the browser looks (40-80 s).
TEST_P(ViewLive, ABrowserSeesEveryAgentAndTheStepAdvance) {
  const auto& c = GetParam();
  ScratchDir dir("dds-view");
  const int port = ViewPort(c.domain);
  const std::string url = "http://127.0.0.1:" + std::to_string(port) + "/";
  const int sh = LaunchInBackground(dir, c.domain, "60",
                                    " --rate 15 --view " + std::to_string(port), c.scenario);
  ASSERT_TRUE(WaitForFrames(url, 90)) << ReadTextFile(dir.File("launch.err"));
  ASSERT_TRUE(WaitForSteps(url, 90)) << ReadTextFile(dir.File("launch.err"));
  const auto first = PageDom(url, 1500);
  EXPECT_EQ(Count(first, "class=\"agent\""), c.agents) << first.substr(0, 2000);
  EXPECT_EQ(Count(first, "class=\"node stationary "), c.stationary);
  EXPECT_NE(first.find(">live<"), std::string::npos);
  // The pursuit authority's belief reaches the page (one PursuitBelief per step from the planner).
  if (c.scenario.find("pursuit") != std::string::npos) {
    EXPECT_NE(first.find("id=\"belief-legend\">belief: "), std::string::npos)
        << first.substr(0, 2000);
  }
  const auto second = PageDom(url, 1500);
  EXPECT_GT(Shown(second, "step"), Shown(first, "step")) << "the live step does not advance";
  std::cout << c.scenario << ": the page showed " << Shown(second, "fps") << " frames/s, lag "
            << Shown(second, "lag") << " ms (median), " << Shown(second, "sps") << " steps/s\n";
  EXPECT_GE(Shown(second, "fps"), 5);  // the page polls every 50 ms; 10+ on a quiet machine
  EXPECT_TRUE(PageScreenshot(url, ScreenshotPath(c.shot)));
  kill(LauncherPid(dir), SIGINT);
  EXPECT_EQ(WaitExit(sh, 60), 0);
}

INSTANTIATE_TEST_SUITE_P(
    Missions, ViewLive,
    ::testing::Values(LiveCase{kScenario, 156, 2, 6, "live-visitation.png"},
                      LiveCase{"sim/scenarios/pursuit-A2.json", 157, 2, 9, "live-pursuit.png"}),
    [](const auto& p) { return p.param.domain == 156 ? "Visitation" : "Pursuit"; });

// The viewer is an observer with best-effort readers: the set neither waits for it nor records
// it. A browser watches the lock-step run while it lasts.
TEST(ViewLiveSet, ASetWithAViewerRecordsWhatOneProcessRecords) {
  ScratchDir dir("dds-view-equal");
  const int port = ViewPort(158);
  const std::string url = "http://127.0.0.1:" + std::to_string(port) + "/";
  const auto browser = RunShell(Chromium() + " --virtual-time-budget=20000 --dump-dom '" + url +
                                "' > /dev/null 2>&1 & echo $!");
  const auto r = Launch(dir, 158, "central", "60", kScenario, {"--view", std::to_string(port)});
  kill(std::stoi(browser.out), SIGKILL);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("the set's view: " + url), std::string::npos) << r.err;
  EXPECT_NE(ReadTextFile(dir.File("logs/view.log")).find("observing run"), std::string::npos)
      << ReadTextFile(dir.File("logs/view.log"));
  EXPECT_TRUE(EqualsInProcessRun(dir.File("run.vrec"), kScenario, {"--mission-time", "60"}));
}

}  // namespace
}  // namespace vigil::test
