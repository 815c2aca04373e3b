#pragma once
/// \file
/// The one Monte Carlo runner of vigil (the pursuit sweeps of seed §3.3.7 and the placement study
/// of §4.6 both use it): a parallel for over run indices with cancellation and progress, the
/// per-run seeds, and the statistics the reports print (quantiles, means with confidence
/// intervals).
///
/// Reproducibility is the caller's and this file's shared promise: run `r` draws all of its
/// randomness from RunSeed(seed, r) (or MakeRng(seed, r)), never from the thread that runs it, so
/// results do not depend on `threads`; combine per-run results in run order, or exactly (integer
/// counts), never in completion order.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "core/common/rng.h"

namespace vigil::sim {

struct MonteCarloOptions {
  int threads = 1;        ///< worker threads, the calling thread included (< 1 means 1)
  std::size_t chunk = 1;  ///< runs a worker claims at once (amortises the claim for tiny runs)
  /// Once set, workers claim no further chunks (runs already started finish).
  const std::atomic<bool>* cancel = nullptr;
  /// Called after each chunk with the number of runs it held, from the worker threads.
  std::function<void(std::size_t runs)> on_done;
};

/// Calls body(run, worker) once for every run in [0, runs) on options.threads threads; `worker`
/// in [0, threads) names the thread (for per-worker accumulators). Returns, per run, 1 when it
/// ran and 0 when cancellation left it out. Exceptions from `body` propagate (the first one)
/// after every thread has stopped.
std::vector<char> ParallelFor(std::size_t runs, const MonteCarloOptions& options,
                              const std::function<void(std::size_t run, int worker)>& body);

/// The seed of run `run` of a study with master seed `seed`.
inline std::uint64_t RunSeed(std::uint64_t seed, std::uint64_t run) {
  return DeriveSeed(seed, run);
}

/// The q-quantile of `values` (q in [0, 1]) by linear interpolation between order statistics
/// (q = 0.5 is the median, q = 1 the maximum); 0 when there are none.
double Quantile(std::vector<double> values, double q);

/// Mean of a sample with its sample standard deviation and the 95 % normal-approximation
/// half-width 1.96 sd / sqrt(n) (sd = 0 for one value; all 0 for none).
struct MeanEstimate {
  int n = 0;
  double mean = 0.0;
  double sd = 0.0;
  double ci95 = 0.0;
};
MeanEstimate EstimateMean(const std::vector<double>& values);

}  // namespace vigil::sim
