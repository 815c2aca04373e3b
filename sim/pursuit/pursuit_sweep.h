#pragma once
/// \file
/// The Monte Carlo of seed §3.3.7: missions over a grid of search depths and cost configurations
/// (beta, gamma), `runs` missions per point, on a pool of threads. Run r of every point uses the
/// seed DeriveSeed(seed, r) (common random numbers: the same intruders meet every planner and
/// configuration), so results depend neither on the number of threads nor on sharding, and any
/// run can be replayed alone.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <utility>
#include <vector>

#include "sim/mission_spec.h"
#include "sim/pursuit/pursuit_mission.h"

namespace vigil::sim {

struct SweepPoint {
  double depth = 1.0;
  double beta = 1.0;
  double gamma = 1.0;
};

struct SweepSpec {
  pursuit::PursuitProblem problem;  ///< depth and costs are overridden per point
  pursuit::PlannerKind planner = pursuit::PlannerKind::kAction;
  std::vector<double> depths;
  std::vector<std::pair<double, double>> costs;  ///< (beta, gamma)
  int runs = 80;
  std::uint64_t seed = 1;
  int shard_index = 0;  ///< 0-based; this process runs jobs with index % shard_count == shard_index
  int shard_count = 1;
  std::uint64_t planner_work_limit = 0;
  double planner_seconds = 0.0;
  /// When set, every mission is flown on the runtime's components in one process (the lock-step
  /// of the scenario's process plan, in this spec's variant: the planner's authority or the
  /// agents' replicas) instead of the event-driven loop; the point's problem and the run's seed
  /// replace the scenario's. Null: the event-driven loop (RunPursuitMission).
  std::shared_ptr<const MissionSpec> runtime;
};

struct SweepRow {
  SweepPoint point;
  int run = 0;
  std::uint64_t seed = 0;
  PursuitMetrics metrics;
};

/// The seed of run `run` (shared by every point of a sweep).
std::uint64_t SweepRunSeed(std::uint64_t seed, int run);
/// The problem of one point.
pursuit::PursuitProblem PointProblem(const pursuit::PursuitProblem& base, const SweepPoint& point);

/// One mission on the runtime (SweepSpec::runtime): `base` with `problem`, the planner of
/// `config` and seed `config.seed`, run in one process; the capture counts, idleness and fuel of
/// its samples (the missed-deadline integral, decisions and planner times are not measured: 0).
PursuitMetrics RunPursuitOnRuntime(const MissionSpec& base, const pursuit::PursuitProblem& problem,
                                   const PursuitMissionConfig& config);

/// Runs this shard's jobs on `threads` threads; rows come back in job order (point-major, then
/// run). `on_done` is called after each run (from worker threads); `cancel` stops early (rows of
/// unfinished runs are left out).
std::vector<SweepRow> RunSweep(const SweepSpec& spec, int threads,
                               const std::function<void()>& on_done = {},
                               const std::atomic<bool>* cancel = nullptr);

struct PointSummary {
  SweepPoint point;
  int runs = 0;
  double mean = 0.0;  ///< mean capture index
  double sd = 0.0;
  double ci95 = 0.0;  ///< half-width of the 95 % confidence interval of the mean (1.96 sd/sqrt n)
};

/// Groups rows by point (in first-seen order).
std::vector<PointSummary> SummarizeSweep(const std::vector<SweepRow>& rows);

}  // namespace vigil::sim
