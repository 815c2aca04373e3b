// Properties the seed proves or states for Chapter 4, on seeded random instances.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/common/rng.h"
#include "core/placement/fusion.h"
#include "core/placement/solver.h"
#include "core/placement/study.h"

namespace vigil::placement {
namespace {

PlacementProblem Random(int n, int g, Estimator e, Objective o, std::uint64_t run,
                        bool coloc = true) {
  Rng rng = MakeRng(20261213, run);
  StudyConfig c;
  c.nodes = n;
  c.agents = g;
  c.estimator = e;
  PlacementProblem p = RandomStudyProblem(c, rng);
  p.objective = o;
  p.allow_colocation = coloc;
  return p;
}

TEST(MarkovChain, StationaryDistributionIsInvariantAndNormalised) {
  for (std::uint64_t run = 0; run < 50; ++run) {
    const PlacementProblem p =
        Random(2 + static_cast<int>(run % 5), 1, Estimator::kMle, Objective::kFisher, run);
    ASSERT_FALSE(p.graph.Validate()) << p.graph.Validate()->ToString();
    const Eigen::MatrixXd P = p.graph.TransitionMatrix();
    const Eigen::VectorXd pi = StationaryDistribution(P);
    EXPECT_NEAR(pi.sum(), 1.0, 1e-12);
    EXPECT_LT((pi.transpose() * P - pi.transpose()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_GT(pi.minCoeff(), 0.0);
    const auto rho = LocationPriors(p.graph, pi);
    EXPECT_NEAR(std::accumulate(rho.begin(), rho.end(), 0.0), 1.0, 1e-12);
  }
}

TEST(MarkovChain, RecurrenceTimesMatchRenewalFormula) {
  // b_i = (Σ_j pi_j c_j) / pi_i: the mean time between visits of node i in a semi-Markov walk.
  for (std::uint64_t run = 0; run < 50; ++run) {
    const PlacementProblem p =
        Random(2 + static_cast<int>(run % 5), 1, Estimator::kMle, Objective::kFisher, run);
    const Eigen::MatrixXd P = p.graph.TransitionMatrix();
    const Eigen::VectorXd pi = StationaryDistribution(P);
    const Eigen::VectorXd c = P.cwiseProduct(p.graph.TravelTimes()).rowwise().sum();
    const Eigen::VectorXd b = NodeRecurrenceTimes(p.graph);
    const double mean_step = pi.dot(c);
    for (int i = 0; i < p.graph.num_nodes; ++i) EXPECT_NEAR(b(i), mean_step / pi(i), 1e-9 * b(i));
    const auto all = LocationRecurrenceTimes(p.graph);
    for (std::size_t k = 0; k < p.graph.edges.size(); ++k) {
      const auto& e = p.graph.edges[k];
      EXPECT_NEAR(all[static_cast<std::size_t>(p.graph.num_nodes) + k],
                  mean_step / (pi(e.from) * e.probability), 1e-9 * all[k]);
    }
  }
}

TEST(MarkovChain, RecurrenceTimesAgreeWithLongWalk) {
  const PlacementProblem p = Random(4, 1, Estimator::kMle, Objective::kFisher, 7);
  const auto b = LocationRecurrenceTimes(p.graph);
  const int n = p.graph.num_nodes;
  Rng rng = MakeRng(99, 0);
  std::vector<double> last(b.size(), -1.0), sum(b.size(), 0.0);
  std::vector<int> count(b.size(), 0);
  auto visit = [&](std::size_t l, double t) {
    if (last[l] >= 0) sum[l] += t - last[l], ++count[l];
    last[l] = t;
  };
  int cur = 0;
  double t = 0.0;
  for (int s = 0; s < 400000; ++s) {
    visit(static_cast<std::size_t>(cur), t);
    const double u = Uniform01(rng);
    double acc = 0.0;
    std::size_t chosen = 0;
    for (std::size_t k = 0; k < p.graph.edges.size(); ++k) {
      const auto& e = p.graph.edges[k];
      if (e.from != cur) continue;
      chosen = k;
      acc += e.probability;
      if (u < acc) break;
    }
    visit(static_cast<std::size_t>(n) + chosen, t);  // edge entered at time t
    t += p.graph.edges[chosen].length / p.graph.speed;
    cur = p.graph.edges[chosen].to;
  }
  for (std::size_t l = 0; l < b.size(); ++l) {
    ASSERT_GT(count[l], 1000);
    EXPECT_NEAR(sum[l] / count[l], b[l], 0.05 * b[l]) << "location " << l;
  }
}

TEST(MarkovChain, ValidateNamesTheBadField) {
  MarkovGraph g;
  g.num_nodes = 2;
  g.edges = {{0, 1, 1.0, 3.0}, {1, 0, 0.5, 3.0}};
  ASSERT_TRUE(g.Validate());
  EXPECT_EQ(g.Validate()->field, "nodes[1]");
  g.edges[1].probability = 1.0;
  EXPECT_FALSE(g.Validate());
  g.edges[0].length = -1;
  EXPECT_EQ(g.Validate()->field, "edges[0].length");
  g.edges[0].length = 1;
  g.edges.push_back({1, 1, 0.1, 1.0});
  EXPECT_EQ(g.Validate()->field, "edges[2].to");
  g.edges.pop_back();
  g.num_nodes = 3;  // node 2 unreachable
  g.edges.push_back({2, 0, 1.0, 1.0});
  EXPECT_EQ(g.Validate()->field, "nodes[2]");
}

TEST(Fusion, MleMatchesDirectMinimisationAndVariance) {
  Rng rng = MakeRng(5, 0);
  for (int trial = 0; trial < 50; ++trial) {
    const int k = 1 + trial % 4;
    Eigen::MatrixXd a(k, k);
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < k; ++j) a(i, j) = Uniform01(rng) - 0.5;
    const Eigen::MatrixXd r = a * a.transpose() + Eigen::MatrixXd::Identity(k, k) * (0.5 + trial);
    Eigen::VectorXd z(k);
    for (int i = 0; i < k; ++i) z(i) = 10 * Uniform01(rng);
    // (4.7): minimise h(x) = (z - x1)ᵀ R⁻¹ (z - x1) by golden-section search.
    const Eigen::MatrixXd rinv = r.inverse();
    auto h = [&](double x) {
      const Eigen::VectorXd d = z - Eigen::VectorXd::Constant(k, x);
      return d.dot(rinv * d);
    };
    double lo = -100, hi = 100;
    for (int it = 0; it < 200; ++it) {
      const double m1 = lo + (hi - lo) * 0.382, m2 = lo + (hi - lo) * 0.618;
      (h(m1) < h(m2) ? hi : lo) = (h(m1) < h(m2) ? m2 : m1);
    }
    EXPECT_NEAR(MleEstimate(r, z), 0.5 * (lo + hi), 1e-6);
    const Eigen::RowVectorXd lambda = MleWeights(r);
    EXPECT_NEAR(lambda.sum(), 1.0, 1e-12);                                        // unbiased
    EXPECT_NEAR(MleVariance(r), (lambda * r * lambda.transpose())(0, 0), 1e-10);  // (4.12)
  }
  // Independent sensors: 1 / tr(R⁻¹) = 1 / Σ 1/σ² (4.16).
  Eigen::MatrixXd d = Eigen::Vector3d(50.68, 32.81, 75.35).asDiagonal();
  EXPECT_NEAR(MleVariance(d), 1.0 / (1 / 50.68 + 1 / 32.81 + 1 / 75.35), 1e-12);
  EXPECT_NEAR(MleVariance(d), 1.0 / d.inverse().trace(), 1e-12);
}

TEST(Fusion, MapMatchesDirectMinimisationAndVariance) {
  Rng rng = MakeRng(6, 0);
  for (int trial = 0; trial < 50; ++trial) {
    const int k = 1 + trial % 4;
    Eigen::VectorXd var(k), z(k);
    for (int i = 0; i < k; ++i) var(i) = 1 + 99 * Uniform01(rng), z(i) = 20 * Uniform01(rng);
    const Eigen::MatrixXd r = var.asDiagonal();
    const double wm = 100 * Uniform01(rng), wv = 1 + 99 * Uniform01(rng);
    // (4.17): minimise (z - x1)ᵀR⁻¹(z - x1)/2 + (x - w̄)²/(2σ_w²).
    auto f = [&](double x) {
      const Eigen::VectorXd d = z - Eigen::VectorXd::Constant(k, x);
      return 0.5 * d.dot(r.inverse() * d) + 0.5 * (x - wm) * (x - wm) / wv;
    };
    double lo = -200, hi = 200;
    for (int it = 0; it < 200; ++it) {
      const double m1 = lo + (hi - lo) * 0.382, m2 = lo + (hi - lo) * 0.618;
      (f(m1) < f(m2) ? hi : lo) = (f(m1) < f(m2) ? m2 : m1);
    }
    EXPECT_NEAR(MapEstimate(r, z, wm, wv), 0.5 * (lo + hi), 1e-6);
    // (4.21)-(4.22): Λ R̃ Λᵀ with Λ = [1, σ_w² 1ᵀR⁻¹] / (1 + σ_w² tr(R⁻¹)).
    const double s = 1 + wv * r.inverse().trace();
    Eigen::RowVectorXd lambda(k + 1);
    lambda(0) = 1 / s;
    const Eigen::RowVectorXd ones = Eigen::RowVectorXd::Ones(k);
    const Eigen::MatrixXd rinv = r.inverse();
    lambda.tail(k) = (wv / s) * (ones * rinv);
    Eigen::MatrixXd rt = Eigen::MatrixXd::Zero(k + 1, k + 1);
    rt.topLeftCorner(1, 1).setConstant(wv);
    rt.bottomRightCorner(k, k) = r;
    EXPECT_NEAR(MapVariance(r, wv), (lambda * rt * lambda.transpose())(0, 0), 1e-9);
  }
}

TEST(Objectives, ThresholdMinimisesMisclassification) {
  for (double rho : {0.01, 0.1, 0.3, 0.5, 0.8}) {
    for (double var : {1.0, 25.0, 80.0}) {
      const double w = 10, b = OptimalThreshold(rho, w, var), s = std::sqrt(var);
      auto pm = [&](double beta) {
        return rho * 0.5 * std::erfc(-(beta - w) / s / std::sqrt(2.0)) +
               (1 - rho) * 0.5 * std::erfc(beta / s / std::sqrt(2.0));
      };
      EXPECT_NEAR(MisclassificationProbability(rho, w, var), pm(b), 1e-12);
      for (double d : {-1.0, -0.1, 0.1, 1.0}) EXPECT_LE(pm(b), pm(b + d) + 1e-15);
    }
  }
}

TEST(Objectives, CoveringAnOutgoingEdgeLowersTheNodePenalty) {
  // The prose of §4.3.4 (not (4.40) taken literally): a covered node's penalty counts only its
  // uncovered outgoing edges.
  PlacementProblem p = Random(4, 2, Estimator::kMle, Objective::kPenalty, 3);
  const PlacementEvaluator ev(p);
  const int n = p.graph.num_nodes;
  const std::vector<int> node_only{0, -1};
  for (std::size_t k = 0; k < p.graph.edges.size(); ++k) {
    if (p.graph.edges[k].from != 0) continue;
    const std::vector<int> with_edge{0, n + static_cast<int>(k)};
    EXPECT_LT(ev.Cost(with_edge), ev.Cost(node_only));
  }
}

TEST(Theorem444, OneAgentFisherAndMisclassificationPlaceIdentically) {
  for (Estimator e : {Estimator::kMle, Estimator::kMap}) {
    for (std::uint64_t run = 0; run < 200; ++run) {
      PlacementProblem p = Random(3 + static_cast<int>(run % 3), 1, e, Objective::kFisher, run);
      const auto f = Solve(p, {});
      p.objective = Objective::kMisclassification;
      const auto m = Solve(p, {});
      ASSERT_EQ(f.status, SolveStatus::kOptimal);
      // The theorem: the Fisher optimum is a misclassification optimum (within the tolerance);
      // the tie-break by information then makes the placements identical.
      const PlacementEvaluator ev(p);
      EXPECT_TRUE(ev.Tied(ev.Cost(f.assignment), m.cost)) << "run " << run;
      EXPECT_EQ(f.assignment, m.assignment) << "run " << run;
    }
  }
}

TEST(Fisher, MleStacksEveryAgentOnTheLargestPrior) {
  for (std::uint64_t run = 0; run < 100; ++run) {
    const int g = 2 + static_cast<int>(run % 2);
    const PlacementProblem p =
        Random(3 + static_cast<int>(run % 2), g, Estimator::kMle, Objective::kFisher, run);
    const PlacementEvaluator ev(p);
    const auto r = Solve(ev, {});
    const auto& rho = ev.priors();
    const int best = static_cast<int>(std::max_element(rho.begin(), rho.end()) - rho.begin());
    for (int l : r.assignment) EXPECT_EQ(l, best) << "run " << run;
  }
}

/// Optimal Fisher information without colocation using the agents in `set` (a bit mask).
double FisherOfSet(PlacementProblem p, std::uint32_t set) {
  if (set == 0) return 0.0;
  std::vector<double> v;
  for (int j = 0; j < p.NumAgents(); ++j)
    if (set & (1u << j)) v.push_back(p.variances[static_cast<std::size_t>(j)]);
  p.variances = v;
  const auto r = Solve(p, {});
  return r.value;
}

TEST(Fisher, WithoutColocationMonotoneAndSubmodular) {
  // Propositions 4.4.1 and 4.4.2 on every Γ ⊆ Ψ and x ∉ Ψ of 4 agents.
  for (Estimator e : {Estimator::kMle, Estimator::kMap}) {
    for (std::uint64_t run = 0; run < 12; ++run) {
      const PlacementProblem p = Random(3, 4, e, Objective::kFisher, run, false);
      std::vector<double> f(16);
      for (std::uint32_t s = 0; s < 16; ++s) f[s] = FisherOfSet(p, s);
      for (std::uint32_t psi = 0; psi < 16; ++psi) {
        for (std::uint32_t gamma = psi;; gamma = (gamma - 1) & psi) {
          EXPECT_LE(f[gamma], f[psi] + 1e-12);
          for (std::uint32_t x = 1; x < 16; x <<= 1) {
            if (psi & x) continue;
            EXPECT_GE(f[gamma | x] - f[gamma], f[psi | x] - f[psi] - 1e-12);
          }
          if (gamma == 0) break;
        }
      }
    }
  }
}

TEST(Solvers, GreedyIsExactForFisherWithoutColocation) {
  for (std::uint64_t run = 0; run < 100; ++run) {
    const PlacementProblem p =
        Random(3 + static_cast<int>(run % 2), 1 + static_cast<int>(run % 3),
               run % 2 ? Estimator::kMap : Estimator::kMle, Objective::kFisher, run, false);
    const PlacementEvaluator ev(p);
    const auto ex = Solve(ev, {});
    const auto gr = Solve(ev, {.kind = SolverKind::kGreedy});
    EXPECT_TRUE(ev.Tied(ex.cost, gr.cost)) << "run " << run;
  }
}

TEST(Solvers, ExhaustiveIsOptimalAndKOptFromGreedyUsuallyReachesIt) {
  int reached_k1 = 0, reached_k2 = 0, total = 0;
  for (Objective o : {Objective::kFisher, Objective::kMisclassification, Objective::kPenalty}) {
    for (std::uint64_t run = 0; run < 60; ++run) {
      const PlacementProblem p =
          Random(3 + static_cast<int>(run % 2), 2 + static_cast<int>(run % 2),
                 run % 3 ? Estimator::kMap : Estimator::kMle, o, run);
      const PlacementEvaluator ev(p);
      const auto ex = Solve(ev, {});
      const auto gr = Solve(ev, {.kind = SolverKind::kGreedy});
      const auto k1 = Solve(ev, {.kind = SolverKind::kKOpt, .k = 1, .start = gr.assignment});
      const auto k2 = Solve(ev, {.kind = SolverKind::kKOpt, .k = 2, .start = gr.assignment});
      ASSERT_EQ(ex.status, SolveStatus::kOptimal);
      EXPECT_NEAR(ex.cost, ev.Cost(ex.assignment), 1e-12);
      for (const auto* r : {&gr, &k1, &k2}) {
        EXPECT_TRUE(r->cost >= ex.cost || ev.Tied(r->cost, ex.cost)) << "run " << run;
        EXPECT_NEAR(r->cost, ev.Cost(r->assignment), 1e-12);
      }
      EXPECT_TRUE(k2.cost <= k1.cost || ev.Tied(k1.cost, k2.cost));
      reached_k1 += ev.Tied(k1.cost, ex.cost);
      reached_k2 += ev.Tied(k2.cost, ex.cost);
      ++total;
    }
  }
  std::printf("k-opt from greedy reached the exhaustive optimum: k=1 %d/%d, k=2 %d/%d\n",
              reached_k1, total, reached_k2, total);
  EXPECT_GE(reached_k2, total * 9 / 10);
  EXPECT_GE(reached_k1, total / 2);
}

/// Every placement in lexicographic order, each costed with Cost(), under the exhaustive
/// solver's rule (solver.h): least cost, ties by more Fisher information, then the first.
PlacementResult EveryPlacement(const PlacementEvaluator& ev) {
  const int g = ev.num_agents(), m = ev.num_locations();
  PlacementResult best;
  double info = 0.0;
  std::vector<int> a(static_cast<std::size_t>(g), 0);
  for (;;) {
    bool repeats = false;
    for (int j = 0; j < g; ++j)
      for (int k = 0; k < j; ++k)
        repeats = repeats || a[static_cast<std::size_t>(j)] == a[static_cast<std::size_t>(k)];
    if (ev.problem().allow_colocation || !repeats) {
      const double c = ev.Cost(a);
      if (best.assignment.empty() || (c < best.cost && !ev.Tied(c, best.cost))) {
        best.assignment = a, best.cost = c, best.tie_count = 1, info = ev.Information(a);
      } else if (ev.Tied(c, best.cost)) {
        ++best.tie_count;
        const double i = ev.Information(a);
        if (i > info && !ev.Tied(i, info)) best.assignment = a, best.cost = c, info = i;
      }
    }
    int j = g - 1;
    while (j >= 0 && ++a[static_cast<std::size_t>(j)] == m) a[static_cast<std::size_t>(j--)] = 0;
    if (j < 0) return best;
  }
}

TEST(Solvers, ExhaustiveSearchPrunesNothingThatCouldWin) {
  // The search skips placements by bounds (the greedy placement's cost, the agents' least
  // marginal costs): it must still return what costing every placement returns, ties included.
  int instances = 0;
  for (Objective o : {Objective::kFisher, Objective::kMisclassification, Objective::kPenalty}) {
    for (std::uint64_t run = 0; run < 40; ++run) {
      PlacementProblem p =
          Random(3 + static_cast<int>(run % 2), 1 + static_cast<int>(run % 3),
                 run % 2 ? Estimator::kMap : Estimator::kMle, o, run, run % 5 != 0);
      if (run % 4 == 0) std::fill(p.variances.begin(), p.variances.end(), 10.0);  // mirror ties
      const PlacementEvaluator ev(p);
      const PlacementResult want = EveryPlacement(ev);
      const PlacementResult got = Solve(ev, {});
      ASSERT_EQ(got.status, SolveStatus::kOptimal);
      EXPECT_EQ(got.assignment, want.assignment) << ObjectiveName(o) << " run " << run;
      EXPECT_EQ(got.tie_count, want.tie_count) << ObjectiveName(o) << " run " << run;
      EXPECT_EQ(got.cost, want.cost) << ObjectiveName(o) << " run " << run;
      ++instances;
    }
  }
  EXPECT_EQ(instances, 120);
}

TEST(Solvers, TiesAreReportedAndBrokenLexicographically) {
  PlacementProblem p = Random(3, 2, Estimator::kMap, Objective::kFisher, 1, false);
  p.variances = {10.0, 10.0};  // identical agents: every optimum has a mirror image
  const auto r = Solve(p, {});
  ASSERT_EQ(r.status, SolveStatus::kOptimal);
  EXPECT_EQ(r.tie_count, 2u);
  ASSERT_EQ(r.ties.size(), 2u);
  EXPECT_EQ(r.ties[0], r.assignment);
  EXPECT_LT(r.ties[0], r.ties[1]);
  EXPECT_EQ(r.ties[1], (std::vector<int>{r.assignment[1], r.assignment[0]}));
}

TEST(Solvers, StopConditionEndsExhaustiveSearch) {
  const PlacementProblem p = Random(4, 3, Estimator::kMle, Objective::kPenalty, 2);
  const auto r = Solve(p, {}, StopCondition::AfterWork(512));
  EXPECT_EQ(r.status, SolveStatus::kStopped);
  EXPECT_FALSE(r.assignment.empty());
  EXPECT_LT(r.stats.nodes_expanded, 4096u);
}

/// The walk of Table 4.3 done step by step, as the seed describes it (§4.6.2), with the study's
/// random numbers: the roaming object's node and edge drawn from MakeRng(seed, 0), each covered
/// location classifying each step with the uniform of (key, step, location).
WalkMetrics DirectWalk(const PlacementEvaluator& ev, const std::vector<int>& placement, int steps,
                       std::uint64_t seed) {
  const MarkovGraph& g = ev.problem().graph;
  const int n = g.num_nodes;
  const std::vector<double> recurrence = LocationRecurrenceTimes(g);
  const std::uint64_t key = DeriveSeed(seed, 1) ^ 0x5bd1e9955bd1e995ULL;
  Rng rng = MakeRng(seed, 0);
  double u = Uniform01(rng), acc = 0.0;
  int cur = n - 1;
  for (int i = 0; i < n; ++i) {
    acc += ev.stationary()(i);
    if (u < acc) {
      cur = i;
      break;
    }
  }
  WalkMetrics w;
  double age = 0.0, t = 0.0;
  for (int s = 0; s < steps; ++s) {
    u = Uniform01(rng);
    std::size_t pick = g.edges.size();
    double cum = 0.0;
    for (std::size_t k = 0; k < g.edges.size(); ++k) {
      if (g.edges[k].from != cur) continue;
      cum += g.edges[k].probability;
      pick = k;  // the last out-edge when the sum rounds below u
      if (u < cum) break;
    }
    const GraphEdge& e = g.edges[pick];
    const int edge = n + static_cast<int>(pick);
    const double dt = e.length / g.speed;
    for (const auto& [loc, mask] : ev.Covered(placement)) {
      const ErrorRates r = ev.Errors(loc, mask);
      const auto h = Mix64(key ^ Mix64((static_cast<std::uint64_t>(s) << 16) ^
                                       static_cast<std::uint64_t>(loc))) >>
                     11;
      const double v = static_cast<double>(h) * 0x1.0p-53;
      if (loc == cur || loc == edge) {
        ++w.passages;
        if (v < r.miss) {
          ++w.misses;
        } else {
          const double at = loc == cur ? t : t + dt / 2.0;
          const double d = recurrence[static_cast<std::size_t>(loc)];
          age += d * std::ceil(at / d) - at;
          ++w.detections;
        }
      } else {
        ++w.absent;
        if (v >= 1.0 - r.false_alarm) ++w.false_alarms;
      }
    }
    t += dt;
    cur = e.to;
  }
  w.mean_age = w.detections ? age / static_cast<double>(w.detections) : 0.0;
  return w;
}

TEST(Study, TheWalkCountsWhatAStepByStepWalkCounts) {
  // The study walks a column of uniforms per covered location (four at a time where the CPU has
  // AVX2) and counts at the object's passages: the counts must be those of the direct walk.
  for (std::uint64_t run = 0; run < 12; ++run) {
    const PlacementProblem p =
        Random(3 + static_cast<int>(run % 2), 1 + static_cast<int>(run % 3),
               run % 2 ? Estimator::kMap : Estimator::kMle, Objective::kPenalty, run);
    const PlacementEvaluator ev(p);
    const auto placement = Solve(ev, {}).assignment;
    const WalkMetrics got = WalkPlacement(ev, placement, 2001, 40 + run);
    const WalkMetrics want = DirectWalk(ev, placement, 2001, 40 + run);
    EXPECT_EQ(got.passages, want.passages) << "run " << run;
    EXPECT_EQ(got.misses, want.misses) << "run " << run;
    EXPECT_EQ(got.detections, want.detections) << "run " << run;
    EXPECT_EQ(got.absent, want.absent) << "run " << run;
    EXPECT_EQ(got.false_alarms, want.false_alarms) << "run " << run;
    EXPECT_GT(got.passages, 0u) << "run " << run;
    EXPECT_NEAR(got.mean_age, want.mean_age, 1e-9 * std::max(1.0, want.mean_age)) << "run " << run;
  }
}

TEST(Study, RowsDoNotDependOnThreadingOrder) {
  StudyConfig c;
  c.nodes = 3;
  c.agents = 2;
  c.estimator = Estimator::kMap;
  c.walk_steps = 200;
  StudyTally forward, backward;
  for (std::uint64_t r = 0; r < 40; ++r) forward.Add(RunStudyInstance(c, 11, r));
  for (std::uint64_t r = 40; r-- > 0;) backward.Add(RunStudyInstance(c, 11, r));
  EXPECT_EQ(forward.all, backward.all);
  EXPECT_EQ(forward.pair, backward.pair);
  EXPECT_EQ(forward.winner, backward.winner);
  EXPECT_EQ(forward.all[0] + forward.all[1] + forward.all[2], 40u);
}

TEST(Study, ComparisonAndMinimumRules) {
  EXPECT_EQ(Compare({1, 2}, {1, 2}), Relation::kIdentical);
  EXPECT_EQ(Compare({1, 2}, {2, 1}), Relation::kSimilar);
  EXPECT_EQ(Compare({1, 1}, {1, 2}), Relation::kDistinct);
  EXPECT_EQ(MinimumOf({0.1, 0.2, 0.3}), Winner::kFisher);
  EXPECT_EQ(MinimumOf({0.2, 0.2, 0.1}), Winner::kPenalty);
  EXPECT_EQ(MinimumOf({0.0, 0.0, 0.0}), Winner::kAllEqual);
  EXPECT_EQ(MinimumOf({0.1, 0.1, 0.3}), Winner::kOther);
}

}  // namespace
}  // namespace vigil::placement
