#include "sim/pursuit/pursuit_sweep.h"

#include <cmath>
#include <thread>

namespace vigil::sim {

std::uint64_t SweepRunSeed(std::uint64_t seed, int run) {
  return DeriveSeed(seed, static_cast<std::uint64_t>(run));
}

pursuit::PursuitProblem PointProblem(const pursuit::PursuitProblem& base, const SweepPoint& point) {
  pursuit::PursuitProblem p = base;
  p.search_depth = point.depth;
  p.beta = point.beta;
  p.gamma = point.gamma;
  return p;
}

std::vector<SweepRow> RunSweep(const SweepSpec& spec, int threads,
                               const std::function<void()>& on_done,
                               const std::atomic<bool>* cancel) {
  std::vector<SweepPoint> points;
  for (double d : spec.depths) {
    for (const auto& [b, g] : spec.costs) points.push_back({d, b, g});
  }
  std::vector<pursuit::PursuitProblem> problems;
  for (const auto& pt : points) problems.push_back(PointProblem(spec.problem, pt));
  struct Job {
    int point, run;
  };
  std::vector<Job> jobs;
  const int count = std::max(1, spec.shard_count);
  std::size_t index = 0;
  for (int p = 0; p < static_cast<int>(points.size()); ++p) {
    for (int r = 0; r < spec.runs; ++r, ++index) {
      if (static_cast<int>(index % static_cast<std::size_t>(count)) == spec.shard_index)
        jobs.push_back({p, r});
    }
  }
  std::vector<SweepRow> rows(jobs.size());
  std::vector<char> done(jobs.size(), 0);
  std::atomic<std::size_t> next{0};
  auto worker = [&]() {
    for (;;) {
      if (cancel != nullptr && cancel->load()) return;
      const std::size_t k = next.fetch_add(1);
      if (k >= jobs.size()) return;
      const Job& job = jobs[k];
      PursuitMissionConfig config;
      config.planner = spec.planner;
      config.seed = SweepRunSeed(spec.seed, job.run);
      config.planner_work_limit = spec.planner_work_limit;
      config.planner_seconds = spec.planner_seconds;
      const auto result = RunPursuitMission(problems[static_cast<std::size_t>(job.point)], config);
      rows[k] = {points[static_cast<std::size_t>(job.point)], job.run, config.seed, result.metrics};
      done[k] = 1;
      if (on_done) on_done();
    }
  };
  const int n = std::max(1, threads);
  std::vector<std::thread> pool;
  for (int t = 1; t < n; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  std::vector<SweepRow> finished;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    if (done[k]) finished.push_back(std::move(rows[k]));
  }
  return finished;
}

std::vector<PointSummary> SummarizeSweep(const std::vector<SweepRow>& rows) {
  std::vector<PointSummary> out;
  std::vector<std::vector<double>> values;
  auto same = [](const SweepPoint& a, const SweepPoint& b) {
    return a.depth == b.depth && a.beta == b.beta && a.gamma == b.gamma;
  };
  for (const auto& row : rows) {
    std::size_t k = 0;
    while (k < out.size() && !same(out[k].point, row.point)) ++k;
    if (k == out.size()) {
      out.push_back({row.point, 0, 0, 0, 0});
      values.emplace_back();
    }
    values[k].push_back(row.metrics.capture_index);
  }
  for (std::size_t k = 0; k < out.size(); ++k) {
    const auto& v = values[k];
    double mean = 0;
    for (double x : v) mean += x;
    mean /= static_cast<double>(v.size());
    double var = 0;
    for (double x : v) var += (x - mean) * (x - mean);
    const double sd = v.size() > 1 ? std::sqrt(var / static_cast<double>(v.size() - 1)) : 0.0;
    out[k].runs = static_cast<int>(v.size());
    out[k].mean = mean;
    out[k].sd = sd;
    out[k].ci95 = 1.96 * sd / std::sqrt(static_cast<double>(v.size()));
  }
  return out;
}

}  // namespace vigil::sim
