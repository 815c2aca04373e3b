#include "core/common/stop_condition.h"

#include <algorithm>

namespace vigil {

StopCondition StopCondition::AfterSeconds(double seconds) {
  StopCondition c;
  const auto budget = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(std::max(0.0, seconds)));
  c.deadline_ = Clock::now() + budget;
  return c;
}

StopCondition StopCondition::AfterWork(std::uint64_t units) {
  StopCondition c;
  c.work_limit_ = units;
  return c;
}

StopCondition StopCondition::OnFlag(const std::atomic<bool>* flag) {
  StopCondition c;
  if (flag) c.cancel_.push_back(flag);
  return c;
}

StopCondition StopCondition::AnyOf(std::initializer_list<StopCondition> conditions) {
  StopCondition c;
  for (const StopCondition& o : conditions) {
    c.deadline_ = std::min(c.deadline_, o.deadline_);
    c.work_limit_ = std::min(c.work_limit_, o.work_limit_);
    c.cancel_.insert(c.cancel_.end(), o.cancel_.begin(), o.cancel_.end());
  }
  return c;
}

bool StopCondition::HasBudget() const {
  return deadline_ != Clock::time_point::max() ||
         work_limit_ != std::numeric_limits<std::uint64_t>::max();
}

bool StopCondition::ShouldStop() const {
  State& s = *state_;
  if (s.tripped.load(std::memory_order_relaxed)) return true;
  bool stop = false;
  for (const std::atomic<bool>* flag : cancel_) {
    if (flag->load(std::memory_order_relaxed)) stop = true;
  }
  if (s.work.load(std::memory_order_relaxed) >= work_limit_) stop = true;
  if (!stop && deadline_ != Clock::time_point::max()) {
    // Reading the clock costs ~20 ns; solvers poll in tight loops, so sample it.
    if ((s.polls.fetch_add(1, std::memory_order_relaxed) & 63u) == 0u &&
        Clock::now() >= deadline_) {
      stop = true;
    }
  }
  if (stop) s.tripped.store(true, std::memory_order_relaxed);
  return stop;
}

bool StopCondition::Charge(std::uint64_t units) const {
  state_->work.fetch_add(units, std::memory_order_relaxed);
  return ShouldStop();
}

}  // namespace vigil
