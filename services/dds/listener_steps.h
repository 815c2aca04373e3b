#pragma once
/// \file
/// Lock-step steps taken by the transport's listener threads (docs/runtime.md, "Cost and scale",
/// "Steps taken where their last sample arrives").
///
/// A member's steady-state step needs nothing but its inbox: once the Clock of its next step and
/// every sample that Clock announces are in, the step can run at once. Waking the lock-step
/// thread for it cost one futex wake-up and one context switch per process and step (measured
/// with tools/bench_dds_floor: answering from the listener was 7-20 % more steps/s). So while
/// the lock-step thread waits with a StepOffer (DdsTransport::Wait), the listener thread that
/// stores a sample asks the offer whether a step can be taken now and, if so, takes it there:
/// the offer takes the inbox under the transport's lock, and the work it returns (the step and
/// its writes) runs outside the lock, in the same thread.
///
/// Ownership: the caller's state (the member's next step, its components) belongs to whichever
/// thread holds the transport's lock, or to the one thread running a step (busy()). While one
/// runs, no other thread evaluates the offer or the waiter's predicate; it looks again when done.

#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <utility>

namespace vigil::ddsbus {

/// Under the transport's lock: the work of the next step if it can be taken now (the offer has
/// then taken the step's inbox and advanced the caller's state), else an empty function.
template <typename Store>
using StepOffer = std::function<std::function<void()>(Store&)>;

/// The state of the steps offered to listener threads. Every member function is called with the
/// transport's lock held (TakeAll releases it while a step runs).
template <typename Store>
class ListenerSteps {
 public:
  /// The offer of the Wait in progress (null: none).
  void Install(const StepOffer<Store>* offer) { offer_ = offer; }
  /// A thread is running a step now: the caller's state is not to be read.
  bool busy() const { return busy_; }
  /// Steps taken since construction.
  std::uint64_t taken() const { return taken_; }

  /// Takes every step the offer grants now, each run with `lock` released. Returns false (and
  /// does nothing) when another thread is running one. A step that throws ends the offer: its
  /// exception is kept for the waiting thread (TakeError), which rethrows it.
  bool TakeAll(std::unique_lock<std::mutex>& lock, Store& store) {
    if (busy_) return false;
    while (offer_ != nullptr && !error_) {
      auto work = (*offer_)(store);
      if (!work) break;
      busy_ = true;
      lock.unlock();
      std::exception_ptr error;
      try {
        work();
      } catch (...) {
        error = std::current_exception();
      }
      lock.lock();
      busy_ = false;
      ++taken_;
      if (error) {
        error_ = error;
        offer_ = nullptr;
      }
    }
    return true;
  }
  /// The exception a step threw (then cleared), or null.
  std::exception_ptr TakeError() { return std::exchange(error_, nullptr); }
  bool failed() const { return static_cast<bool>(error_); }

 private:
  const StepOffer<Store>* offer_ = nullptr;
  bool busy_ = false;
  std::uint64_t taken_ = 0;
  std::exception_ptr error_;
};

}  // namespace vigil::ddsbus
