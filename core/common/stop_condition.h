#pragma once
/// \file
/// When a long computation must give up and return its best answer so far.
///
/// Every solver in vigil takes a StopCondition argument instead of deciding for itself how long it
/// may run (the shape of OMPL's planner termination conditions). A condition combines an optional
/// wall-clock budget, an optional budget of work units (nodes expanded, iterations) and any number
/// of external cancellation flags (set from a signal handler or another thread).

#include <atomic>
#include <chrono>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <memory>
#include <vector>

namespace vigil {

class StopCondition {
 public:
  using Clock = std::chrono::steady_clock;

  /// Never stops: the solver runs to completion.
  StopCondition() = default;

  /// Stops once `seconds` of wall-clock time have passed since this call.
  static StopCondition AfterSeconds(double seconds);
  /// Stops once `units` work units have been charged with Charge().
  static StopCondition AfterWork(std::uint64_t units);
  /// Stops when `*flag` becomes true. The flag must outlive the condition.
  static StopCondition OnFlag(const std::atomic<bool>* flag);

  /// Stops as soon as any of `conditions` would: the earliest deadline, the smallest work budget
  /// and every cancellation flag of all of them. The work charged to the result starts at zero.
  static StopCondition AnyOf(std::initializer_list<StopCondition> conditions);

  /// True when the solver should stop now. Cheap: reads the clock at most every 64 calls.
  bool ShouldStop() const;
  /// Charges `units` of work and returns ShouldStop().
  bool Charge(std::uint64_t units = 1) const;
  /// True when a time or work budget (not cancellation) was set.
  bool HasBudget() const;

 private:
  struct State {
    std::atomic<std::uint64_t> work{0};
    std::atomic<std::uint64_t> polls{0};
    std::atomic<bool> tripped{false};
  };
  Clock::time_point deadline_ = Clock::time_point::max();
  std::uint64_t work_limit_ = std::numeric_limits<std::uint64_t>::max();
  std::vector<const std::atomic<bool>*> cancel_;
  std::shared_ptr<State> state_ = std::make_shared<State>();
};

}  // namespace vigil
