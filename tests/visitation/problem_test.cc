// VisitationProblem::Validate (field paths of the scenario file) and the slack dynamics
// (3.5)-(3.9).
#include <gtest/gtest.h>

#include <cmath>

#include "core/visitation/slack_dynamics.h"
#include "core/visitation/visitation_problem.h"

namespace vigil::visitation {
namespace {

VisitationProblem Three() {
  VisitationProblem p;
  p.speed = 2.0;
  p.objects = {{1, "a", {0, 0}, 10}, {2, "b", {6, 8}, 12}, {3, "c", {6, 0}, 20}};
  return p;
}

std::string FieldOf(const VisitationProblem& p) {
  const auto e = p.Validate();
  return e ? e->field : "";
}

TEST(VisitationProblem, ValidatesWithScenarioFieldNames) {
  EXPECT_FALSE(Three().Validate().has_value());
  VisitationProblem p = Three();
  p.objects.resize(1);
  EXPECT_EQ(FieldOf(p), "stationary");
  p = Three();
  p.objects[1].deadline = 0;
  EXPECT_EQ(FieldOf(p), "stationary[1].deadline");
  p.objects[1].deadline = -3;
  EXPECT_EQ(FieldOf(p), "stationary[1].deadline");
  p.objects[1].deadline = std::nan("");
  EXPECT_EQ(FieldOf(p), "stationary[1].deadline");
  p = Three();
  p.objects[2].id = 1;
  EXPECT_EQ(FieldOf(p), "stationary[2].id");
  EXPECT_NE(p.Validate()->got.find("stationary[0]"), std::string::npos);
  p.objects[2].id = 0;
  EXPECT_EQ(FieldOf(p), "stationary[2].id");
  p = Three();
  p.objects[2].position = p.objects[0].position;
  EXPECT_EQ(FieldOf(p), "stationary[2].position");
  p = Three();
  p.speed = 0;
  EXPECT_EQ(FieldOf(p), "mobile[0].speed");
  p.speed = -1;
  EXPECT_EQ(FieldOf(p), "mobile[0].speed");
  p = Three();
  p.start_id = 9;
  EXPECT_EQ(FieldOf(p), "mobile[0].start_stationary");
  p.start_id = 3;
  EXPECT_FALSE(p.Validate().has_value());
  EXPECT_EQ(p.StartIndex(), 2);
}

TEST(SlackDynamics, StepLowersEverySlackAndResetsTheDestination) {
  const VisitationProblem p = Three();
  SlackState s = InitialState(p);  // (3.5)
  EXPECT_EQ(s.at, 0);
  EXPECT_EQ(s.slack, p.Deadlines());
  const Eigen::MatrixXd t = p.TravelTimes();
  EXPECT_DOUBLE_EQ(t(0, 1), 5.0);  // distance 10 at speed 2 (3.8)
  const StepOutcome o = ApplyStep(s, 1, t(0, 1), p.Deadlines());
  EXPECT_FALSE(o.overdue);
  EXPECT_DOUBLE_EQ(o.arrival_slack, 7.0);
  EXPECT_DOUBLE_EQ(o.min_arrival_slack, 5.0);
  EXPECT_EQ(s.at, 1);
  EXPECT_DOUBLE_EQ(s.time, 5.0);
  EXPECT_DOUBLE_EQ(s.slack(0), 5.0);
  EXPECT_DOUBLE_EQ(s.slack(1), 12.0);  // reset (3.9)
  EXPECT_DOUBLE_EQ(s.slack(2), 15.0);
}

TEST(SlackDynamics, OverdueWhenASlackWouldCrossZeroBeforeItsReset) {
  const VisitationProblem p = Three();
  SlackState s = InitialState(p);
  s.slack(0) = 1.0;  // object a has 1 time unit left
  s.at = 2;
  s.time = 4.0;
  const SlackState before = s;
  const StepOutcome o = ApplyStep(s, 1, 4.0, p.Deadlines());  // c -> b takes 4
  EXPECT_TRUE(o.overdue);
  EXPECT_EQ(o.overdue_object, 0);
  EXPECT_DOUBLE_EQ(o.overdue_time, 5.0);
  EXPECT_EQ(s.slack, before.slack);  // state untouched
  // The destination itself counts: reaching it late is overdue too.
  SlackState s2 = InitialState(p);
  s2.slack(1) = 3.0;
  EXPECT_TRUE(ApplyStep(s2, 1, 5.0, p.Deadlines()).overdue);
  // Exactly on time (within the tolerance) is met.
  SlackState s3 = InitialState(p);
  s3.slack(1) = 5.0 - 0.5 * kSlackTolerance;
  EXPECT_FALSE(ApplyStep(s3, 1, 5.0, p.Deadlines()).overdue);
}

}  // namespace
}  // namespace vigil::visitation
