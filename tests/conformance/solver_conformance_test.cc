// The promises of the one solver shape (core/common/solve_status.h), checked for every solver and
// planner of the core, the way OMPL tests every planner against one harness:
//  - an invalid problem, and invalid options, give kInvalid with the field path first;
//  - a stop condition that has already fired gives kStopped (with the best answer so far where the
//    solver promises one);
//  - the same problem, options and seed give the same answer;
//  - the message is never empty, and stats.proven_bound is set only with a proof (kOptimal).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <functional>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "core/common/rng.h"
#include "core/fuel/tour_search.h"
#include "core/marsupial/marsupial_solver.h"
#include "core/placement/solver.h"
#include "core/placement/study.h"
#include "core/pursuit/planner.h"
#include "core/visitation/random_problem.h"
#include "core/visitation/visitation_solver.h"
#include "tests/fuel/fuel_test_util.h"
#include "tests/pursuit/pursuit_fixtures.h"

namespace vigil {
namespace {

/// What the harness sees of a result: its summary and a printed fingerprint of its answer.
struct Outcome {
  SolveSummary summary;
  std::string answer;
};

/// One solver under test. `solve` runs it on a valid problem with valid options; the two
/// `invalid_*` run it with one field made invalid (empty when the solver has no such input).
struct Case {
  std::string name;
  std::function<Outcome(const StopCondition&)> solve;
  std::function<Outcome()> invalid_problem;
  std::string problem_field;
  std::function<Outcome()> invalid_options;
  std::string options_field;
  /// The solver promises an answer even when stopped before it started (the pursuit planners
  /// always return an action for every idle agent; k-opt keeps its start).
  bool answers_when_stopped = false;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

template <class Result>
Outcome Summarise(const Result& r, std::string answer) {
  return {static_cast<const SolveSummary&>(r), std::move(answer)};
}

std::string Print(const std::vector<int>& v) {
  std::ostringstream s;
  for (int x : v) s << x << ' ';
  return s.str();
}

std::string PrintNumber17(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

/// Builds the Case of a solver from its valid problem and options: `solve(problem, options,
/// stop)` runs it, `answer(result)` prints its answer, `break_problem` / `break_options` make
/// one field invalid (empty `break_options`: the solver has no options that can be invalid).
template <class Problem, class Options, class SolveFn, class AnswerFn>
Case MakeCase(std::string name, const Problem& problem, const Options& options, SolveFn solve,
              AnswerFn answer, std::type_identity_t<std::function<void(Problem&)>> break_problem,
              std::string problem_field,
              std::type_identity_t<std::function<void(Options&)>> break_options,
              std::string options_field) {
  Case c;
  c.name = std::move(name);
  c.solve = [=](const StopCondition& stop) {
    const auto r = solve(problem, options, stop);
    return Summarise(r, answer(r));
  };
  c.invalid_problem = [=] {
    Problem p = problem;
    break_problem(p);
    const auto r = solve(p, options, StopCondition());
    return Summarise(r, answer(r));
  };
  c.problem_field = std::move(problem_field);
  if (break_options) {
    c.invalid_options = [=] {
      Options o = options;
      break_options(o);
      const auto r = solve(problem, o, StopCondition());
      return Summarise(r, answer(r));
    };
    c.options_field = std::move(options_field);
  }
  return c;
}

// --- visitation (seed §3.1) ---------------------------------------------------------------------

Case VisitationCase(const visitation::VisitationOptions& options) {
  const bool heuristic = options.method == visitation::VisitationMethod::kHeuristic;
  return MakeCase(
      "visitation_" + options.SolverName(), visitation::RandomVisitationProblem(11, 4), options,
      [](const auto& p, const auto& o, const StopCondition& stop) {
        return visitation::Solve(p, o, stop);
      },
      [](const visitation::VisitationResult& r) {
        std::vector<int> visits;
        for (const auto& s : r.steps) visits.push_back(s.to);
        return Print(visits) + (r.regime ? "periodic" : "");
      },
      [](visitation::VisitationProblem& p) { p.objects[1].deadline = -1.0; },
      "stationary[1].deadline",
      heuristic ? [](visitation::VisitationOptions& o) { o.simulation.max_steps = 0; }
                : std::function<void(visitation::VisitationOptions&)>(),
      "simulation.max_steps");
}

// --- fuel (seed §3.2) ---------------------------------------------------------------------------

Case FuelCase() {
  fuel::SearchBounds options;
  options.max_cycle_length = 6;
  return MakeCase(
      "fuel", fuel::testutil::TwoObjectsOneDepot(), options,
      [](const auto& p, const auto& o, const StopCondition& stop) {
        return fuel::Solve(p, o, stop);
      },
      [](const fuel::FuelResult& r) {
        const fuel::PricedSchedule* best = r.Best();
        return best ? Print(best->visits) + PrintNumber17(best->cost_rate) : "";
      },
      [](fuel::FuelProblem& p) { p.vehicle.speed = 0.0; }, "mobile[0].speed",
      [](fuel::SearchBounds& o) { o.max_cycle_length = 65; }, "fuel.max_cycle_length");
}

// --- placement (seed §4.4) ----------------------------------------------------------------------

Case PlacementCase(placement::SolverKind kind) {
  Rng rng = MakeRng(20261216, 3);
  placement::StudyConfig config;
  config.nodes = 4;
  config.agents = 2;
  placement::SolverOptions options;
  options.kind = kind;
  Case c = MakeCase(
      "placement_" + placement::SolverName(kind), placement::RandomStudyProblem(config, rng),
      options,
      [](const auto& p, const auto& o, const StopCondition& stop) {
        return placement::Solve(p, o, stop);
      },
      [](const placement::PlacementResult& r) {
        return Print(r.assignment) + PrintNumber17(r.cost);
      },
      [](placement::PlacementProblem& p) { p.variances[1] = -1.0; }, "agent_variances[1]",
      [](placement::SolverOptions& o) { o.k = 0; }, "solver.k");
  c.answers_when_stopped = kind == placement::SolverKind::kKOpt;
  return c;
}

// --- marsupial (seed §5.2) ----------------------------------------------------------------------

Case MarsupialCase() {
  marsupial::MarsupialProblem problem;  // Table 5.1 A1 with v_p = w_p = s_p = 1
  problem.carrier_start = Point2(-5.0, 20.0);
  problem.carrier = {2.0, 0.5, 2.0};
  problem.passenger = {1.0, 1.0, 1.0};
  marsupial::SolverOptions options;
  options.starts = 3;
  options.grid = 4;
  options.seed = 5;
  return MakeCase(
      "marsupial", problem, options,
      [](const auto& p, const auto& o, const StopCondition& stop) {
        return marsupial::Solve(p, o, stop);
      },
      [](const marsupial::MarsupialResult& r) {
        std::string s = PrintNumber17(r.cost) + ":";
        for (double x : r.x) s += PrintNumber17(x) + " ";
        return s;
      },
      [](marsupial::MarsupialProblem& p) { p.reflectivity = -1.0; }, "reflectivity",
      [](marsupial::SolverOptions& o) { o.starts = 0; }, "solver.starts");
}

// --- pursuit (seed §3.3) ------------------------------------------------------------------------

/// The pursuit problem and the authority's knowledge, owned (PlanProblem borrows them).
struct Decision {
  pursuit::PursuitProblem problem;
  pursuit::PlanRequest request;
};

Case PursuitCase(pursuit::PlannerKind kind) {
  Decision d{pursuit::testing::SmallProblem(pursuit::testing::SquareRoads(), 2), {}};
  d.problem.search_depth = 1.0;
  d.request.state = pursuit::InitialState(d.problem);
  d.request.latest = {1, 0.0};
  Case c = MakeCase(
      std::string("pursuit_") + pursuit::PlannerName(kind), d, pursuit::PlanOptions{kind, 17},
      [](const Decision& x, const pursuit::PlanOptions& o, const StopCondition& stop) {
        return pursuit::Solve({x.problem, x.request}, o, stop);
      },
      [](const pursuit::PlanResult& r) {
        if (r.action.empty()) return std::string();
        std::string s = Print(r.action) + "/";
        for (const auto& a : r.plan) s += Print(a) + "|";
        return s + PrintNumber17(r.cost);
      },
      [](Decision& x) { x.request.state.slack.pop_back(); }, "request.state.slack",
      [](pursuit::PlanOptions& o) { o.planner = static_cast<pursuit::PlannerKind>(7); },
      "pursuit.planner");
  c.answers_when_stopped = true;
  return c;
}

std::vector<Case> AllSolvers() {
  visitation::VisitationOptions mm2;
  mm2.heuristic = *visitation::ParseHeuristic("mm2");
  visitation::VisitationOptions edf;
  visitation::VisitationOptions exact;
  exact.method = visitation::VisitationMethod::kExact;
  return {VisitationCase(edf),
          VisitationCase(mm2),
          VisitationCase(exact),
          FuelCase(),
          PlacementCase(placement::SolverKind::kExhaustive),
          PlacementCase(placement::SolverKind::kGreedy),
          PlacementCase(placement::SolverKind::kKOpt),
          MarsupialCase(),
          PursuitCase(pursuit::PlannerKind::kAction),
          PursuitCase(pursuit::PlannerKind::kLocal)};
}

class SolverConformance : public ::testing::TestWithParam<Case> {};

bool StartsWithField(const std::string& message, const std::string& field) {
  return message.rfind(field + ":", 0) == 0;
}

TEST_P(SolverConformance, InvalidProblemIsRejectedWithItsFieldPath) {
  const Case& c = GetParam();
  const Outcome o = c.invalid_problem();
  EXPECT_EQ(o.summary.status, SolveStatus::kInvalid) << o.summary.message;
  EXPECT_TRUE(StartsWithField(o.summary.message, c.problem_field)) << o.summary.message;
  EXPECT_FALSE(o.summary.HasAnswer());
}

TEST_P(SolverConformance, InvalidOptionsAreRejectedWithTheirFieldPath) {
  const Case& c = GetParam();
  if (!c.invalid_options) GTEST_SKIP() << c.name << " takes no options that can be invalid";
  const Outcome o = c.invalid_options();
  EXPECT_EQ(o.summary.status, SolveStatus::kInvalid) << o.summary.message;
  EXPECT_TRUE(StartsWithField(o.summary.message, c.options_field)) << o.summary.message;
}

TEST_P(SolverConformance, AStopConditionThatHasFiredGivesStopped) {
  const Case& c = GetParam();
  const std::atomic<bool> fired{true};
  const Outcome o = c.solve(StopCondition::OnFlag(&fired));
  EXPECT_EQ(o.summary.status, SolveStatus::kStopped) << o.summary.message;
  EXPECT_FALSE(o.summary.message.empty());
  if (c.answers_when_stopped) {
    EXPECT_FALSE(o.answer.empty()) << "no best-so-far answer";
  }
}

TEST_P(SolverConformance, TheSameSeedGivesTheSameAnswer) {
  const Case& c = GetParam();
  const Outcome a = c.solve({}), b = c.solve({});
  EXPECT_NE(a.summary.status, SolveStatus::kInvalid) << a.summary.message;
  EXPECT_EQ(a.summary.status, b.summary.status);
  EXPECT_EQ(a.answer, b.answer);
  EXPECT_EQ(a.summary.stats.nodes_expanded, b.summary.stats.nodes_expanded);
}

TEST_P(SolverConformance, MessagesAreNeverEmptyAndBoundsOnlyProven) {
  const Case& c = GetParam();
  const std::atomic<bool> fired{true};
  std::vector<Outcome> all = {c.solve({}), c.solve(StopCondition::OnFlag(&fired)),
                              c.solve(StopCondition::AfterWork(3)), c.invalid_problem()};
  if (c.invalid_options) all.push_back(c.invalid_options());
  for (const Outcome& o : all) {
    EXPECT_FALSE(o.summary.message.empty()) << SolveStatusName(o.summary.status);
    if (o.summary.status != SolveStatus::kOptimal) {
      EXPECT_TRUE(std::isnan(o.summary.stats.proven_bound))
          << SolveStatusName(o.summary.status) << " claims a proven bound "
          << o.summary.stats.proven_bound;
    }
  }
}

std::string CaseName(const ::testing::TestParamInfo<Case>& param) { return param.param.name; }

INSTANTIATE_TEST_SUITE_P(EverySolver, SolverConformance, ::testing::ValuesIn(AllSolvers()),
                         CaseName);

}  // namespace
}  // namespace vigil
