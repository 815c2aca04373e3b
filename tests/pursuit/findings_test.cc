// The seed's qualitative findings of §3.3.7 on reduced sweeps of the shipped scenarios (200 runs
// per point instead of 80 x 3 cost configurations, cost (t_mission^2, 1)): with
// mobileAgentsAction the capture index rises with the search depth (area A, depths 0.3 to 1.5),
// it is at least that of localSearch at the larger depth, and faster mobile agents capture more
// (A3 > A2, B2 > B1). Runs are paired (run r meets the same intruders at every depth and for both
// planners), so differences are judged on the per-run differences, with their 95 % interval.
// What does not reproduce (area B past depth 0.9) is in docs/pursuit.md, "Findings".
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "services/convert/pursuit_convert.h"
#include "sim/pursuit/pursuit_sweep.h"
#include "tests/support/test_support.h"

namespace vigil::sim {
namespace {

constexpr int kRuns = 200;
constexpr double kBeta = 900.0, kGamma = 1.0;

// Capture index per depth, per run.
using Table = std::map<double, std::vector<double>>;

Table Sweep(const std::string& scenario, pursuit::PlannerKind planner,
            const std::vector<double>& depths) {
  const auto sc =
      convert::LoadPursuitScenario(test::SourcePath("sim/scenarios/" + scenario + ".json"));
  SweepSpec spec;
  spec.problem = sc.problem;
  spec.planner = planner;
  spec.depths = depths;
  spec.costs = {{kBeta, kGamma}};
  spec.runs = kRuns;
  spec.seed = 1;
  Table t;
  for (const auto& row : RunSweep(spec, 2)) {
    auto& v = t[row.point.depth];
    v.resize(kRuns);
    v[static_cast<std::size_t>(row.run)] = row.metrics.capture_index;
  }
  return t;
}

double Mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

struct Diff {
  double mean = 0, half_width = 0;  // of b - a, paired
};

Diff Paired(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> d(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) d[i] = b[i] - a[i];
  const double m = Mean(d);
  double ss = 0;
  for (double x : d) ss += (x - m) * (x - m);
  const double sd = std::sqrt(ss / static_cast<double>(d.size() - 1));
  return {m, 1.96 * sd / std::sqrt(static_cast<double>(d.size()))};
}

TEST(PursuitFindings, CaptureIndexRisesWithDepthAndFasterAgentsCaptureMore) {
  const std::vector<double> depths{0.3, 0.9, 1.5};
  const Table a2 = Sweep("pursuit-A2", pursuit::PlannerKind::kAction, depths);
  const Table a3 = Sweep("pursuit-A3", pursuit::PlannerKind::kAction, depths);
  for (const auto* t : {&a2, &a3}) {
    const char* name = t == &a2 ? "A2" : "A3";
    EXPECT_LT(Mean(t->at(0.3)), Mean(t->at(0.9))) << name;
    EXPECT_LT(Mean(t->at(0.9)), Mean(t->at(1.5))) << name;
    const Diff rise = Paired(t->at(0.3), t->at(1.5));
    EXPECT_GT(rise.mean, rise.half_width)
        << name << ": depth 0.3 -> 1.5 rises by " << rise.mean << " +/- " << rise.half_width;
  }
  for (double d : depths) EXPECT_GT(Mean(a3.at(d)), Mean(a2.at(d))) << "depth " << d;

  const Table b1 = Sweep("pursuit-B1", pursuit::PlannerKind::kAction, {0.3, 0.9});
  const Table b2 = Sweep("pursuit-B2", pursuit::PlannerKind::kAction, {0.3, 0.9});
  for (double d : {0.3, 0.9}) {
    const Diff faster = Paired(b1.at(d), b2.at(d));
    EXPECT_GT(faster.mean, faster.half_width) << "B2 - B1 at depth " << d;
  }
}

TEST(PursuitFindings, MobileAgentsActionIsAtLeastLocalSearchAtTheLargerDepth) {
  const Table action = Sweep("pursuit-A2", pursuit::PlannerKind::kAction, {1.5});
  const Table local = Sweep("pursuit-A2", pursuit::PlannerKind::kLocal, {1.5});
  const Diff d = Paired(local.at(1.5), action.at(1.5));
  // "At least": the paired difference action - local is not significantly negative.
  EXPECT_GT(d.mean, -d.half_width) << "action - local = " << d.mean << " +/- " << d.half_width;
}

}  // namespace
}  // namespace vigil::sim
