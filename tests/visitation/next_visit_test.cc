// The one-decision API: EDF (3.11), one-step (3.13/3.14 read with the reset), two-step (3.16/3.17
// as printed), k-step search with branch and bound against full enumeration, base-point starts
// and excluded (claimed) objects.
#include "core/visitation/next_visit.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "core/common/geometry.h"
#include "core/common/rng.h"

namespace vigil::visitation {
namespace {

Heuristic H(const std::string& name) {
  auto h = ParseHeuristic(name);
  EXPECT_TRUE(h.has_value()) << name;
  return h.value_or(Heuristic{});
}

/// A random state: n objects in a 100 x 100 square, speed 10, slacks in [0.3 r, r].
NextVisitQuery RandomQuery(std::uint64_t seed, int n, bool at_base) {
  Rng rng = MakeRng(seed, 3);
  std::vector<Point2> pts;
  NextVisitQuery q;
  q.slack.resize(n);
  q.deadlines.resize(n);
  for (int j = 0; j < n; ++j) {
    pts.emplace_back(100 * Uniform01(rng), 100 * Uniform01(rng));
    q.deadlines(j) = 5 + 30 * Uniform01(rng);
    q.slack(j) = q.deadlines(j) * (0.3 + 0.7 * Uniform01(rng));
  }
  q.travel = DistanceMatrix(pts) / 10.0;
  if (at_base) {
    const Point2 base(50 * Uniform01(rng), 50 * Uniform01(rng));
    q.from_here.resize(n);
    for (int j = 0; j < n; ++j)
      q.from_here(j) = (pts[static_cast<std::size_t>(j)] - base).norm() / 10;
    q.current_object = -1;
  } else {
    q.current_object = static_cast<int>(rng() % static_cast<std::uint64_t>(n));
    q.slack(q.current_object) = q.deadlines(q.current_object);
  }
  return q;
}

TEST(DecideNextVisit, SizesThatDisagreeThrowInEveryBuild) {
  NextVisitQuery q = RandomQuery(3, 4, false);
  q.deadlines.conservativeResize(3);  // one deadline short
  EXPECT_THROW(DecideNextVisit(q, *ParseHeuristic("mm2")), std::invalid_argument);
}

TEST(ParseHeuristic, NamesAndDepths) {
  EXPECT_EQ(H("edf").kind, HeuristicKind::kEarliestDeadline);
  EXPECT_EQ(H("mm1").kind, HeuristicKind::kMaxMinSlack);
  EXPECT_EQ(H("ms7").depth, 7);
  EXPECT_EQ(H("mm12").Name(), "mm12");
  EXPECT_EQ(H("mm1").EffectiveFinalVisit(), FinalVisit::kAfterReset);
  EXPECT_EQ(H("mm2").EffectiveFinalVisit(), FinalVisit::kBeforeReset);
  for (const char* bad : {"", "mm", "mm0", "mm01", "mx2", "ms13", "edf1", "MM2", "mm-1"}) {
    EXPECT_FALSE(ParseHeuristic(bad).has_value()) << bad;
  }
}

TEST(DecideNextVisit, EarliestDeadlineSkipsCurrentAndExcludedAndBreaksTiesLow) {
  NextVisitQuery q;
  q.slack = Eigen::Vector4d(1.0, 5.0, 3.0, 3.0 + 1e-12);
  q.deadlines = Eigen::Vector4d(9, 9, 9, 9);
  q.travel = Eigen::Matrix4d::Ones() - Eigen::Matrix4d::Identity();
  q.current_object = 0;  // least slack, but the agent is there (3.7)
  EXPECT_EQ(DecideNextVisit(q, H("edf")).next, 2);
  q.excluded = {false, false, true, false};
  EXPECT_EQ(DecideNextVisit(q, H("edf")).next, 3);
  q.excluded = {false, true, true, true};
  EXPECT_FALSE(DecideNextVisit(q, H("edf")).next.has_value());
  EXPECT_FALSE(DecideNextVisit(q, H("mm3")).next.has_value());
}

/// The printed formulas, written out literally for a check independent of the search code.
double Score316(const NextVisitQuery& q, int i, int l) {
  const int p = q.current_object;
  const double a = q.travel(p, i), b = q.travel(i, l);
  double m = std::numeric_limits<double>::infinity();
  for (int j = 0; j < q.slack.size(); ++j) {
    m = std::min(m, q.slack(j) - a);
    if (j != i) m = std::min(m, q.slack(j) - a - b);
  }
  return std::min(m, q.deadlines(i) - b);
}
double Score317(const NextVisitQuery& q, int i, int l) {
  const int p = q.current_object;
  const double a = q.travel(p, i), b = q.travel(i, l);
  double s = q.deadlines(i) - b;
  for (int j = 0; j < q.slack.size(); ++j) {
    if (j != i) s += q.slack(j) - a - b;
  }
  return s;
}
/// (3.13)/(3.14) with the destination's slack taken after its reset.
double Score313Reset(const NextVisitQuery& q, int i) {
  double m = q.deadlines(i);
  for (int j = 0; j < q.slack.size(); ++j) {
    if (j != i) m = std::min(m, q.slack(j) - q.travel(q.current_object, i));
  }
  return m;
}
double Score314Reset(const NextVisitQuery& q, int i) {
  double s = q.deadlines(i);
  for (int j = 0; j < q.slack.size(); ++j) {
    if (j != i) s += q.slack(j) - q.travel(q.current_object, i);
  }
  return s;
}

/// argmax with the documented tie rule: within 1e-9 of the best, lowest first step.
int ArgmaxFirst(const std::vector<double>& best) {
  const double top = *std::max_element(best.begin(), best.end());
  for (std::size_t i = 0; i < best.size(); ++i) {
    if (best[i] >= top - kScoreTieTolerance) return static_cast<int>(i);
  }
  return -1;
}

TEST(DecideNextVisit, OneAndTwoStepMatchTheFormulas) {
  const double lowest = -std::numeric_limits<double>::infinity();
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const NextVisitQuery q = RandomQuery(seed, 3 + static_cast<int>(seed % 5), false);
    const int n = static_cast<int>(q.slack.size());
    std::vector<double> mm1(n, lowest), ms1(n, lowest), mm2(n, lowest), ms2(n, lowest);
    for (int i = 0; i < n; ++i) {
      if (i == q.current_object) continue;
      mm1[i] = Score313Reset(q, i);
      ms1[i] = Score314Reset(q, i);
      for (int l = 0; l < n; ++l) {
        if (l == i) continue;
        mm2[i] = std::max(mm2[i], Score316(q, i, l));
        ms2[i] = std::max(ms2[i], Score317(q, i, l));
      }
    }
    EXPECT_EQ(DecideNextVisit(q, H("mm1")).next, ArgmaxFirst(mm1)) << seed;
    EXPECT_EQ(DecideNextVisit(q, H("ms1")).next, ArgmaxFirst(ms1)) << seed;
    const auto d2 = DecideNextVisit(q, H("mm2"));
    EXPECT_EQ(d2.next, ArgmaxFirst(mm2)) << seed;
    EXPECT_NEAR(d2.score, mm2[static_cast<std::size_t>(*d2.next)], 1e-9);
    const auto s2 = DecideNextVisit(q, H("ms2"));
    EXPECT_EQ(s2.next, ArgmaxFirst(ms2)) << seed;
    EXPECT_NEAR(s2.score, ms2[static_cast<std::size_t>(*s2.next)], 1e-9);
    ASSERT_EQ(s2.path.size(), 2u);
    EXPECT_EQ(s2.path[0], *s2.next);
  }
}

TEST(DecideNextVisit, LiteralOneStepReadingIsNearestNeighbour) {
  // Printed literally, (3.13) scores min_j x_j - A(k, i): the nearest object always wins.
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const NextVisitQuery q = RandomQuery(seed, 6, false);
    Heuristic h = H("mm1");
    h.final_visit = FinalVisit::kBeforeReset;
    int nearest = -1;
    for (int j = 0; j < 6; ++j) {
      if (j == q.current_object) continue;
      if (nearest < 0 || q.travel(q.current_object, j) < q.travel(q.current_object, nearest))
        nearest = j;
    }
    EXPECT_EQ(DecideNextVisit(q, h).next, nearest) << seed;
  }
}

TEST(DecideNextVisit, PrunedSearchDecidesLikeFullEnumeration) {
  std::uint64_t pruned_total = 0;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    const int n = 4 + static_cast<int>(seed % 5);
    NextVisitQuery q = RandomQuery(seed, n, seed % 3 == 0);
    if (seed % 4 == 1) {
      q.excluded.assign(static_cast<std::size_t>(n), false);
      q.excluded[seed % static_cast<std::size_t>(n)] = true;
    }
    for (const char* kind : {"mm", "ms"}) {
      for (int k = 1; k <= 5; ++k) {
        for (FinalVisit fv : {FinalVisit::kBeforeReset, FinalVisit::kAfterReset}) {
          Heuristic h = H(kind + std::to_string(k));
          h.final_visit = fv;
          Heuristic full = h;
          full.prune = false;
          const auto a = DecideNextVisit(q, h);
          const auto b = DecideNextVisit(q, full);
          ASSERT_EQ(a.next, b.next) << "seed " << seed << " " << h.Name();
          EXPECT_DOUBLE_EQ(a.score, b.score) << "seed " << seed << " " << h.Name();
          EXPECT_LE(a.nodes, b.nodes);
          pruned_total += a.pruned;
          if (a.next && !q.excluded.empty()) {
            EXPECT_FALSE(q.excluded[static_cast<std::size_t>(*a.next)]);
          }
        }
      }
    }
  }
  EXPECT_GT(pruned_total, 0u);  // the bound does cut something
}

TEST(DecideNextVisit, BasePointStartUsesTravelFromHere) {
  // Two objects; the agent is at a base right next to object 1 (index 1).
  NextVisitQuery q;
  q.slack = Eigen::Vector2d(10, 10);
  q.deadlines = Eigen::Vector2d(10, 10);
  q.travel = (Eigen::Matrix2d() << 0, 5, 5, 0).finished();
  q.from_here = Eigen::Vector2d(4.0, 1.0);
  q.current_object = -1;
  // mm1 (after reset): going to 1 leaves object 0 at 9, going to 0 leaves object 1 at 6.
  const auto d = DecideNextVisit(q, H("mm1"));
  EXPECT_EQ(d.next, 1);
  EXPECT_DOUBLE_EQ(d.score, 9.0);
  EXPECT_EQ(DecideNextVisit(q, H("mm4")).path.size(), 4u);
}

TEST(DecideNextVisit, StopConditionReturnsAnAnswer) {
  const NextVisitQuery q = RandomQuery(5, 10, false);
  Heuristic h = H("ms8");
  h.prune = false;
  const auto d = DecideNextVisit(q, h, StopCondition::AfterWork(5000));
  EXPECT_TRUE(d.stopped);
  EXPECT_TRUE(d.next.has_value());
  EXPECT_NE(d.next, q.current_object);
}

}  // namespace
}  // namespace vigil::visitation
