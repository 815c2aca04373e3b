#include "services/dds/sample_store.h"

#include <chrono>
#include <exception>

namespace vigil::ddsbus {

bool SampleStore::AfterStore(std::unique_lock<std::mutex>& lock) {
  const auto before = steps.taken();
  // Another thread is running a step: it looks at the waiter when it is done.
  if (!steps.TakeAll(lock, rx)) return false;
  if (steps.failed()) return true;
  if (waiter == nullptr) return true;
  // A step taken changed the caller's state: what the waiter saw before no longer holds.
  if (steps.taken() != before) waiter_ready = false;
  if (!waiter_ready) waiter_ready = (*waiter)(rx);
  return waiter_ready;
}

bool SampleStore::Wait(const std::function<bool(Received&)>& ready, double seconds,
                       const std::atomic<bool>* stop, const StepOffer<Received>* offer) {
  const auto span = std::chrono::duration<double>(seconds);
  auto deadline = std::chrono::steady_clock::now() + span;
  std::unique_lock<std::mutex> lock(mu);
  // The listeners evaluate `ready` (and the offer) only while this thread sleeps in wait_for (it
  // holds the lock otherwise) and no step runs, so no two threads run them at once; a true
  // result is not evaluated again unless a step was taken since.
  const auto done = [&](bool result) {
    waiter = nullptr;
    waiter_ready = false;
    steps.Install(nullptr);
    return result;
  };
  steps.Install(offer);
  std::uint64_t taken = steps.taken();
  for (;;) {
    // While a listener runs a step, the caller's state is that thread's: wait until it is done.
    if (!steps.busy()) {
      steps.TakeAll(lock, rx);  // a step that arrived before this thread waited
      if (const auto error = steps.TakeError()) {
        done(false);
        std::rethrow_exception(error);
      }
      if (steps.taken() != taken) {
        taken = steps.taken();
        waiter_ready = false;
        deadline = std::chrono::steady_clock::now() + span;
      }
      if (waiter_ready || ready(rx)) return done(true);
      if ((stop != nullptr && *stop) || std::chrono::steady_clock::now() >= deadline)
        return done(false);
    }
    waiter = &ready;
    cv.wait_for(lock, std::chrono::milliseconds(20));
  }
}

}  // namespace vigil::ddsbus
