#pragma once
/// \file
/// What the transport's listeners fill and a process's lock-step waits on: the Received store
/// under one lock, the Wait in progress (its condition and its step offer), and the hand-over of
/// steps to the listener threads (listener_steps.h). No Fast DDS here: DdsTransport::Impl is a
/// SampleStore plus the Fast DDS entities (dds_transport.cc).

#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>

#include "services/dds/dds_transport.h"
#include "services/dds/listener_steps.h"

namespace vigil::ddsbus {

struct SampleStore {
  std::mutex mu;
  std::condition_variable cv;
  Received rx;
  /// The predicate of the Wait in progress (null when none), evaluated by the listeners after
  /// each stored sample, and whether it held: the waiting thread is woken only then.
  const std::function<bool(Received&)>* waiter = nullptr;
  bool waiter_ready = false;
  ListenerSteps<Received> steps;  ///< the steps offered by the Wait in progress

  /// After a sample was stored (under `lock`): takes the steps offered, then evaluates the
  /// waiter. True when the waiting thread must be woken.
  bool AfterStore(std::unique_lock<std::mutex>& lock);
  /// DdsTransport::Wait: blocks until `ready(rx)` holds (true), `seconds` pass without a step
  /// taken or `*stop` is set (false), meanwhile letting listener threads take what `offer`
  /// grants.
  bool Wait(const std::function<bool(Received&)>& ready, double seconds,
            const std::atomic<bool>* stop, const StepOffer<Received>* offer);
};

}  // namespace vigil::ddsbus
