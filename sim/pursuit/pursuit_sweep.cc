#include "sim/pursuit/pursuit_sweep.h"

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>

#include "sim/in_process_runner.h"
#include "sim/monte_carlo.h"
#include "sim/pursuit/pursuit_setup.h"
#include "sim/run_metrics.h"

namespace vigil::sim {

std::uint64_t SweepRunSeed(std::uint64_t seed, int run) {
  return RunSeed(seed, static_cast<std::uint64_t>(run));
}

pursuit::PursuitProblem PointProblem(const pursuit::PursuitProblem& base, const SweepPoint& point) {
  pursuit::PursuitProblem p = base;
  p.search_depth = point.depth;
  p.beta = point.beta;
  p.gamma = point.gamma;
  return p;
}

namespace {

// Feeds the run's samples to the metrics, keeping none.
class MetricsSink : public RecordSink {
 public:
  explicit MetricsSink(const MissionSpec& spec) : acc_(spec) {}
  void Write(const Envelope& e) override { acc_.Add(e); }
  void EndStep(std::uint64_t) override {}
  void Finish(std::uint64_t, const std::string&) override {}
  RunMetrics Result() const { return acc_.Result(); }

 private:
  MetricsAccumulator acc_;
};

}  // namespace

PursuitMetrics RunPursuitOnRuntime(const MissionSpec& base, const pursuit::PursuitProblem& problem,
                                   const PursuitMissionConfig& config) {
  const auto* setup = base.ConfigAs<PursuitSetup>();
  if (setup == nullptr)
    throw std::invalid_argument("RunPursuitOnRuntime: the mission spec has no pursuit section");
  MissionSpec spec = base;
  auto mine = std::make_shared<PursuitSetup>(*setup);
  mine->problem = problem;
  mine->config.planner = config.planner;
  mine->config.seed = config.seed;
  mine->config.planner_work_limit = config.planner_work_limit;
  mine->config.planner_seconds = config.planner_seconds;
  spec.config = mine;
  spec.seed = config.seed;
  MetricsSink sink(spec);
  RunInProcess(spec, &sink, nullptr);
  const RunMetrics m = sink.Result();
  PursuitMetrics out;
  out.intruders = static_cast<int>(m.intruders);
  out.captured = static_cast<int>(m.captured);
  out.lost = static_cast<int>(m.lost);
  out.capture_index = m.CaptureIndex();
  for (const auto& st : m.stationary) {
    out.idleness_mean.push_back(st.idle_mean);
    out.idleness_max.push_back(st.idle_max);
  }
  for (const auto& a : m.agents) out.fuel_used += a.fuel_used;
  // Not measured on the runtime (left 0): the missed-deadline integral, decisions, planner times.
  return out;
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
  MonteCarloOptions options;
  options.threads = threads;
  options.cancel = cancel;
  if (on_done) options.on_done = [&](std::size_t) { on_done(); };
  const std::vector<char> done = ParallelFor(jobs.size(), options, [&](std::size_t k, int) {
    const Job& job = jobs[k];
    PursuitMissionConfig config;
    config.planner = spec.planner;
    config.seed = SweepRunSeed(spec.seed, job.run);
    config.planner_work_limit = spec.planner_work_limit;
    config.planner_seconds = spec.planner_seconds;
    const auto& problem = problems[static_cast<std::size_t>(job.point)];
    rows[k] = {points[static_cast<std::size_t>(job.point)], job.run, config.seed,
               spec.runtime ? RunPursuitOnRuntime(*spec.runtime, problem, config)
                            : RunPursuitMission(problem, config).metrics};
  });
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
    const MeanEstimate e = EstimateMean(values[k]);
    out[k].runs = e.n;
    out[k].mean = e.mean;
    out[k].sd = e.sd;
    out[k].ci95 = e.ci95;
  }
  return out;
}

}  // namespace vigil::sim
