// The hand-over of lock-step steps to the transport's listener threads
// (services/dds/listener_steps.h). The DDS set tests run it over real domains (every steady-state
// member step goes through it); these check its rules on plain threads: a step runs with the lock
// released, no two run at once, and a step that throws ends the offer and reaches the waiter.
#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "services/dds/listener_steps.h"

namespace vigil {
namespace {

using ddsbus::ListenerSteps;
using ddsbus::StepOffer;

struct Store {
  int ready = 0;  ///< steps that may be taken
  int next = 0;   ///< the caller's state: the next step
};

TEST(ListenerSteps, TakesEveryGrantedStepWithTheLockReleased) {
  std::mutex mu;
  Store store{3, 0};
  int ran = 0;
  const StepOffer<Store> offer = [&](Store& s) -> std::function<void()> {
    if (s.ready == 0) return {};
    --s.ready;
    ++s.next;
    return [&] {
      // The lock is free while the step runs: writes of the step re-enter the transport.
      ASSERT_TRUE(mu.try_lock());
      mu.unlock();
      ++ran;
    };
  };
  ListenerSteps<Store> steps;
  std::unique_lock<std::mutex> lock(mu);
  EXPECT_TRUE(steps.TakeAll(lock, store));  // no offer: nothing to take
  EXPECT_EQ(steps.taken(), 0u);
  steps.Install(&offer);
  EXPECT_TRUE(steps.TakeAll(lock, store));
  EXPECT_TRUE(lock.owns_lock());
  EXPECT_EQ(ran, 3);
  EXPECT_EQ(store.next, 3);
  EXPECT_EQ(steps.taken(), 3u);
  steps.Install(nullptr);
  store.ready = 1;
  EXPECT_TRUE(steps.TakeAll(lock, store));
  EXPECT_EQ(ran, 3);  // uninstalled: the waiter's own loop takes it
}

TEST(ListenerSteps, ASecondThreadDoesNothingWhileAStepRuns) {
  std::mutex mu;
  std::condition_variable cv;
  Store store{1, 0};
  bool inside = false, release = false;
  const StepOffer<Store> offer = [&](Store& s) -> std::function<void()> {
    if (s.ready == 0) return {};
    --s.ready;
    ++s.next;
    return [&] {
      std::unique_lock<std::mutex> l(mu);
      inside = true;
      cv.notify_all();
      cv.wait(l, [&] { return release; });
    };
  };
  ListenerSteps<Store> steps;
  steps.Install(&offer);
  std::thread listener([&] {
    std::unique_lock<std::mutex> lock(mu);
    steps.TakeAll(lock, store);
  });
  {
    std::unique_lock<std::mutex> lock(mu);
    cv.wait(lock, [&] { return inside; });
    EXPECT_TRUE(steps.busy());
    store.ready = 1;  // a second step granted while the first runs
    EXPECT_FALSE(steps.TakeAll(lock, store));
    EXPECT_EQ(store.next, 1);  // not taken here: the running thread takes it when done
    release = true;
    cv.notify_all();
  }
  listener.join();
  std::unique_lock<std::mutex> lock(mu);
  EXPECT_FALSE(steps.busy());
  EXPECT_EQ(store.next, 2);
  EXPECT_EQ(steps.taken(), 2u);
}

TEST(ListenerSteps, AStepThatThrowsEndsTheOfferAndReachesTheWaiter) {
  std::mutex mu;
  Store store{5, 0};
  const StepOffer<Store> offer = [&](Store& s) -> std::function<void()> {
    if (s.ready == 0) return {};
    --s.ready;
    ++s.next;
    return [n = s.next] {
      if (n == 2) throw std::runtime_error("step 2 failed");
    };
  };
  ListenerSteps<Store> steps;
  steps.Install(&offer);
  std::unique_lock<std::mutex> lock(mu);
  EXPECT_TRUE(steps.TakeAll(lock, store));
  EXPECT_TRUE(steps.failed());
  EXPECT_EQ(store.next, 2);  // nothing taken after the failure
  EXPECT_TRUE(steps.TakeAll(lock, store));
  EXPECT_EQ(store.next, 2);
  const auto error = steps.TakeError();
  ASSERT_TRUE(error);
  EXPECT_THROW(std::rethrow_exception(error), std::runtime_error);
  EXPECT_FALSE(steps.failed());
}

}  // namespace
}  // namespace vigil
