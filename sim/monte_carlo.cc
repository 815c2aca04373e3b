#include "sim/monte_carlo.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>

namespace vigil::sim {

std::vector<char> ParallelFor(std::size_t runs, const MonteCarloOptions& options,
                              const std::function<void(std::size_t run, int worker)>& body) {
  std::vector<char> done(runs, 0);
  const std::size_t chunk = std::max<std::size_t>(1, options.chunk);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mu;
  auto work = [&](int worker) {
    for (;;) {
      if (failed.load() || (options.cancel != nullptr && options.cancel->load())) return;
      const std::size_t begin = next.fetch_add(chunk);
      if (begin >= runs) return;
      const std::size_t end = std::min(runs, begin + chunk);
      try {
        for (std::size_t r = begin; r < end; ++r) {
          body(r, worker);
          done[r] = 1;
        }
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mu);
        if (!error) error = std::current_exception();
        failed.store(true);
        return;
      }
      if (options.on_done) options.on_done(end - begin);
    }
  };
  const int threads = std::max(1, options.threads);
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  return done;
}

double Quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double pos = q * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (pos - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

MeanEstimate EstimateMean(const std::vector<double>& values) {
  MeanEstimate e;
  if (values.empty()) return e;
  const auto n = static_cast<double>(values.size());
  double sum = 0.0;
  for (double x : values) sum += x;
  e.n = static_cast<int>(values.size());
  e.mean = sum / n;
  double var = 0.0;
  for (double x : values) var += (x - e.mean) * (x - e.mean);
  e.sd = values.size() > 1 ? std::sqrt(var / (n - 1.0)) : 0.0;
  e.ci95 = 1.96 * e.sd / std::sqrt(n);
  return e;
}

}  // namespace vigil::sim
