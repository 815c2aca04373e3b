// `vigil place study`: §4.6's Monte Carlo (Tables 4.1, 4.2, 4.3) on seeded per-run streams,
// spread over --jobs threads, printed beside the seed's numbers.
#include "tools/vigil/place_study.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/placement/study.h"
#include "services/os/scoped_interrupt.h"
#include "sim/placement/placement_study.h"
#include "tools/common/cli.h"
#include "tools/common/output.h"
#include "tools/common/progress.h"

namespace vigil::cmd {
namespace {

using namespace placement;

/// The seed's Tables 4.1-4.3, transcribed (percentages; -1 = the seed has no such row).
struct SeedRow {
  int n, g;
  Estimator est;
  long sims;
  double all[3];      // Table 4.1: identical, similar, distinct
  double pair[3][3];  // Table 4.2: F-M, F-P, M-P x identical, similar, distinct
};
constexpr Estimator kMle = Estimator::kMle, kMap = Estimator::kMap;
constexpr SeedRow kSeedTables[] = {
    {3, 1, kMle, 1092861, {83.88, 0, 16.12}, {{100, 0, 0}, {83.88, 0, 16.12}, {83.88, 0, 16.12}}},
    {3, 1, kMap, 1187295, {89.67, 0, 10.33}, {{100, 0, 0}, {89.67, 0, 10.33}, {89.67, 0, 10.33}}},
    {3, 2, kMle, 1561495, {0, 0, 100}, {{0, 0, 100}, {0, 0, 100}, {46.1, 35.66, 18.24}}},
    {3,
     2,
     kMap,
     1528106,
     {11.83, 75.72, 12.45},
     {{12.95, 86.51, 0.54}, {40.67, 46.88, 12.45}, {58.24, 29.81, 11.95}}},
    {3, 3, kMle, 299248, {0, 0, 100}, {{0, 0, 100}, {0, 0, 100}, {23.82, 64.72, 11.43}}},
    {3,
     3,
     kMap,
     300572,
     {3.32, 85.93, 10.75},
     {{3.56, 93.76, 2.68}, {6.93, 82.32, 10.75}, {39.84, 51.92, 8.24}}},
    {4, 1, kMle, 5896614, {91.37, 0, 8.63}, {{100, 0, 0}, {91.37, 0, 8.63}, {91.37, 0, 8.63}}},
    {4, 1, kMap, 6401624, {94.49, 0, 5.51}, {{100, 0, 0}, {94.49, 0, 5.51}, {94.49, 0, 5.51}}},
    {4, 2, kMle, 481414, {0, 0, 100}, {{0, 0, 100}, {0, 0, 100}, {46.59, 41.62, 11.79}}},
    {4,
     2,
     kMap,
     471840,
     {12.29, 78.85, 8.86},
     {{13.32, 85.61, 1.07}, {44.68, 46.46, 8.86}, {58.54, 33.61, 7.85}}},
    {4, 3, kMle, 32126, {0, 0, 100}, {{0, 0, 100}, {0, 0, 100}, {17.41, 70.83, 11.76}}},
    {4,
     3,
     kMap,
     31309,
     {3.48, 83.52, 13},
     {{3.87, 90.84, 5.29}, {13.76, 73.28, 12.96}, {34.48, 57.27, 8.24}}},
};
/// Table 4.3: per metric (false alarms, misses, age) F<M,P  M<F,P  P<F,M  F=M=P.
struct SeedQuality {
  int n, g;
  Estimator est;
  double v[3][4];
};
constexpr SeedQuality kSeedQuality[] = {
    {3, 2, kMle, {{51.1, 0, 3, 39.6}, {24.5, 0.9, 8.5, 56.6}, {89.7, 2.9, 2.9, 0}}},
    {3, 2, kMap, {{7.8, 16.8, 7.3, 62.3}, {6.1, 5.2, 7.5, 74.3}, {9.1, 8.3, 9.3, 73.3}}},
    {4, 2, kMle, {{56.3, 0.1, 1.3, 36.5}, {29, 1.1, 5.8, 56.2}, {84.5, 4.7, 3.3, 0}}},
    {4, 2, kMap, {{11.2, 12.6, 8.3, 63.7}, {6.6, 8.7, 4.4, 74.7}, {9.1, 7.1, 10.9, 72.9}}},
    {3, 3, kMle, {{61.8, 0, 0.1, 32}, {37.7, 0.7, 3.2, 49.7}, {97.8, 0.5, 1, 0}}},
    {3, 3, kMap, {{7, 19, 9.8, 58.7}, {8.7, 7.7, 6.9, 69.4}, {14, 9, 9.7, 66.9}}},
    {4, 3, kMle, {{61.2, 0, 0, 32.3}, {39.3, 0.3, 1.9, 51.2}, {95.2, 2.2, 0.8, 0}}},
    {4, 3, kMap, {{15.4, 9.2, 9.5, 60.5}, {7.6, 9.9, 5.7, 70}, {15.1, 6.1, 11.9, 65.9}}},
    {3, 4, kMle, {{66.1, 0, 0, 28.6}, {41.9, 0.1, 2.3, 46.9}, {99.8, 0.1, 0.1, 0}}},
    {3, 4, kMap, {{9.6, 18.3, 9.2, 58.8}, {8.8, 9.1, 6.7, 68.2}, {21.1, 7.1, 8.5, 61.3}}},
};

const SeedRow* FindSeed(const StudyConfig& c) {
  for (const auto& r : kSeedTables)
    if (r.n == c.nodes && r.g == c.agents && r.est == c.estimator) return &r;
  return nullptr;
}
const SeedQuality* FindQuality(const StudyConfig& c) {
  for (const auto& r : kSeedQuality)
    if (r.n == c.nodes && r.g == c.agents && r.est == c.estimator) return &r;
  return nullptr;
}

struct Row {
  StudyConfig config;
  StudyTally tally;
  double seconds = 0.0;
};

std::string Pct(std::uint64_t count, std::uint64_t total) {
  const Proportion p = ProportionOf(count, total);
  char buf[48];
  std::snprintf(buf, sizeof buf, "%6.2f±%.2f", 100 * p.p, 100 * p.half_width);
  return buf;
}

std::string Label(const StudyConfig& c) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%d %d %s", c.nodes, c.agents,
                c.estimator == kMle ? "MLE" : "MAP");
  return buf;
}

void PrintTables(const std::vector<Row>& rows) {
  std::printf("\nTable 4.1: the three schemes together, %% of runs (vigil ±95%% CI | seed)\n");
  std::printf("%-9s %8s  %-12s %-12s %-12s | %8s %7s %7s %7s\n", "n g est", "runs", "identical",
              "similar", "distinct", "sims", "ident.", "similar", "distin.");
  for (const auto& r : rows) {
    const auto& t = r.tally;
    std::printf("%-9s %8llu  %-12s %-12s %-12s |", Label(r.config).c_str(),
                static_cast<unsigned long long>(t.runs), Pct(t.all[0], t.runs).c_str(),
                Pct(t.all[1], t.runs).c_str(), Pct(t.all[2], t.runs).c_str());
    if (const SeedRow* s = FindSeed(r.config)) {
      std::printf(" %8ld %7.2f %7.2f %7.2f\n", s->sims, s->all[0], s->all[1], s->all[2]);
    } else {
      std::printf(" (no seed row)\n");
    }
  }
  const char* pairs[3] = {"Fisher-Misclassification", "Fisher-Penalty",
                          "Misclassification-Penalty"};
  for (std::size_t k = 0; k < 3; ++k) {
    std::printf("\nTable 4.2: %s, %% of runs (vigil ±95%% CI | seed)\n", pairs[k]);
    std::printf("%-9s  %-12s %-12s %-12s | %7s %7s %7s\n", "n g est", "identical", "similar",
                "distinct", "ident.", "similar", "distin.");
    for (const auto& r : rows) {
      const auto& t = r.tally;
      std::printf("%-9s  %-12s %-12s %-12s |", Label(r.config).c_str(),
                  Pct(t.pair[k][0], t.runs).c_str(), Pct(t.pair[k][1], t.runs).c_str(),
                  Pct(t.pair[k][2], t.runs).c_str());
      if (const SeedRow* s = FindSeed(r.config)) {
        std::printf(" %7.2f %7.2f %7.2f\n", s->pair[k][0], s->pair[k][1], s->pair[k][2]);
      } else {
        std::printf(" (no seed row)\n");
      }
    }
  }
  const char* metrics[3] = {"rate of false alarms", "rate of missed detections",
                            "mean detection age"};
  for (std::size_t k = 0; k < 3; ++k) {
    std::printf(
        "\nTable 4.3: %s, %% of runs where the scheme is the strict minimum (vigil | seed)\n",
        metrics[k]);
    std::printf("%-9s  %-12s %-12s %-12s %-12s | %6s %6s %6s %6s\n", "n g est", "F<M,P", "M<F,P",
                "P<F,M", "F=M=P", "F<M,P", "M<F,P", "P<F,M", "F=M=P");
    for (const auto& r : rows) {
      const auto& t = r.tally;
      std::printf("%-9s  %-12s %-12s %-12s %-12s |", Label(r.config).c_str(),
                  Pct(t.winner[k][0], t.runs).c_str(), Pct(t.winner[k][1], t.runs).c_str(),
                  Pct(t.winner[k][2], t.runs).c_str(), Pct(t.winner[k][3], t.runs).c_str());
      if (const SeedQuality* s = FindQuality(r.config)) {
        std::printf(" %6.1f %6.1f %6.1f %6.1f\n", s->v[k][0], s->v[k][1], s->v[k][2], s->v[k][3]);
      } else {
        std::printf(" (no seed row)\n");
      }
    }
  }
  std::printf("\ntime per row:");
  for (const auto& r : rows)
    std::printf(" [%s] %.2f s (%.1f us/run)", Label(r.config).c_str(), r.seconds,
                1e6 * r.seconds / static_cast<double>(std::max<std::uint64_t>(1, r.tally.runs)));
  std::printf("\n");
}

nlohmann::json RowJson(const Row& r) {
  const auto& t = r.tally;
  auto prop = [&](std::uint64_t c) {
    const Proportion p = ProportionOf(c, t.runs);
    return nlohmann::json{{"count", c}, {"fraction", p.p}, {"ci95", p.half_width}};
  };
  nlohmann::json j{{"nodes", r.config.nodes},
                   {"agents", r.config.agents},
                   {"estimator", EstimatorName(r.config.estimator)},
                   {"runs", t.runs},
                   {"walk_steps", r.config.walk_steps},
                   {"seconds", r.seconds}};
  const char* rel[3] = {"identical", "similar", "distinct"};
  const char* pairs[3] = {"fisher_misclassification", "fisher_penalty",
                          "misclassification_penalty"};
  const char* metrics[3] = {"false_alarm_rate", "miss_rate", "mean_detection_age"};
  const char* win[5] = {"fisher", "misclassification", "penalty", "all_equal", "two_tied"};
  for (std::size_t i = 0; i < 3; ++i) j["all"][rel[i]] = prop(t.all[i]);
  for (std::size_t k = 0; k < 3; ++k)
    for (std::size_t i = 0; i < 3; ++i) j["pairs"][pairs[k]][rel[i]] = prop(t.pair[k][i]);
  for (std::size_t k = 0; k < 3; ++k)
    for (std::size_t i = 0; i < 5; ++i) j["minimum"][metrics[k]][win[i]] = prop(t.winner[k][i]);
  if (const SeedRow* s = FindSeed(r.config)) {
    j["seed"]["simulations"] = s->sims;
    for (std::size_t i = 0; i < 3; ++i) j["seed"]["all"][rel[i]] = s->all[i] / 100;
    for (std::size_t k = 0; k < 3; ++k)
      for (std::size_t i = 0; i < 3; ++i)
        j["seed"]["pairs"][pairs[k]][rel[i]] = s->pair[k][i] / 100;
  }
  if (const SeedQuality* s = FindQuality(r.config)) {
    for (std::size_t k = 0; k < 3; ++k)
      for (std::size_t i = 0; i < 4; ++i)
        j["seed"]["minimum"][metrics[k]][win[i]] = s->v[k][i] / 100;
  }
  return j;
}

std::string Csv(const std::vector<Row>& rows) {
  std::ostringstream s;
  s << "nodes,agents,estimator,runs,seconds,all_identical,all_similar,all_distinct";
  for (const char* p : {"fm", "fp", "mp"})
    for (const char* r : {"identical", "similar", "distinct"}) s << ',' << p << '_' << r;
  for (const char* m : {"fa", "miss", "age"})
    for (const char* w : {"f", "m", "p", "equal", "two_tied"}) s << ',' << m << "_min_" << w;
  s << '\n';
  for (const auto& r : rows) {
    const auto& t = r.tally;
    const double n = static_cast<double>(std::max<std::uint64_t>(1, t.runs));
    s << r.config.nodes << ',' << r.config.agents << ',' << EstimatorName(r.config.estimator) << ','
      << t.runs << ',' << r.seconds;
    for (auto c : t.all) s << ',' << static_cast<double>(c) / n;
    for (const auto& p : t.pair)
      for (auto c : p) s << ',' << static_cast<double>(c) / n;
    for (const auto& w : t.winner)
      for (auto c : w) s << ',' << static_cast<double>(c) / n;
    s << '\n';
  }
  return s.str();
}

}  // namespace

int RunPlaceStudy(const std::vector<std::string>& args) {
  cli::ArgParser p("vigil place study",
                   "Monte Carlo comparison of the Fisher, misclassification and penalty placements "
                   "(seed §4.6, Tables 4.1-4.3), printed beside the seed's numbers");
  std::vector<int> nodes{3}, agents{1};
  std::string estimator = "mle", csv_path, json_path;
  std::uint64_t runs = 10000, seed = 1;
  int jobs = 1, walk = 1000;
  bool quiet = false;
  p.Option("nodes", "number(s) of nodes n, e.g. 3,4", &nodes);
  p.Option("agents", "number(s) of stationary agents g, e.g. 1,2,3", &agents);
  p.Option("estimator", "fusion estimator (both = one row each)", &estimator);
  p.Choices("estimator", {"mle", "map", "both"});
  p.Option("runs", "simulations per row", &runs);
  p.Option("jobs", "worker threads (the result does not depend on it)", &jobs);
  p.Option("seed", "master seed; run r of a row uses MakeRng(row seed, r)", &seed);
  p.Option("walk-steps", "steps of the roaming object per run (Table 4.3; 0 = none)", &walk);
  p.Option("csv", "write the rows as CSV", &csv_path);
  p.Option("json", "write the rows as JSON", &json_path);
  p.Switch("quiet", "no progress output", &quiet);
  p.Parse(args);
  if (runs < 1) throw cli::UsageError("--runs must be >= 1");
  if (jobs < 1 || jobs > 256) throw cli::UsageError("--jobs must be between 1 and 256");
  if (walk < 0 || walk > 10000000) throw cli::UsageError("--walk-steps must be between 0 and 10^7");
  std::vector<Estimator> estimators;
  if (estimator != "map") estimators.push_back(kMle);
  if (estimator != "mle") estimators.push_back(kMap);
  std::vector<Row> rows;
  for (int n : nodes) {
    if (n < 2 || n > 8) throw cli::UsageError("--nodes: each n must be between 2 and 8");
    for (int g : agents) {
      if (g < 1 || g > 6) throw cli::UsageError("--agents: each g must be between 1 and 6");
      const double m = n + n * (n - 1.0);
      if (std::pow(m, g) > 2e6) {
        throw cli::UsageError(
            "--nodes " + std::to_string(n) + " --agents " + std::to_string(g) +
            ": (n + |E|)^g placements per scheme is too many for an exhaustive study");
      }
      for (Estimator e : estimators) rows.push_back({{n, g, e, walk}, {}, 0.0});
    }
  }
  Progress progress("place study", runs * rows.size(), quiet);
  const ScopedInterrupt ctrl_c;  // Ctrl-C: print the runs so far, exit 130
  sim::MonteCarloOptions options;
  options.threads = jobs;
  options.chunk = 64;
  options.cancel = ScopedInterrupt::flag();
  options.on_done = [&](std::size_t n) { progress.Add(n); };
  for (auto& r : rows) {
    if (ctrl_c.interrupted()) break;
    const auto t0 = std::chrono::steady_clock::now();
    const std::uint64_t row_seed =
        DeriveSeed(seed, static_cast<std::uint64_t>(r.config.nodes * 100 + r.config.agents * 10 +
                                                    (r.config.estimator == kMle ? 0 : 1)));
    r.tally = sim::RunPlacementStudy(r.config, row_seed, runs, options);
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  progress.Finish();
  if (ctrl_c.interrupted()) {
    std::erase_if(rows, [](const Row& r) { return r.tally.runs == 0; });
    std::fprintf(stderr, "vigil place study: interrupted; the tables hold the runs so far\n");
  }
  PrintTables(rows);
  if (!csv_path.empty()) out::WriteText(csv_path, Csv(rows));
  if (!json_path.empty()) {
    nlohmann::json doc{{"success", true}, {"seed", seed}, {"jobs", jobs}};
    for (const auto& r : rows) doc["rows"].push_back(RowJson(r));
    out::WriteJson(json_path, doc);
  }
  return ctrl_c.interrupted() ? kInterruptedExit : 0;
}

}  // namespace vigil::cmd
