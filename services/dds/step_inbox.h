#pragma once
/// \file
/// A process's lock-step against the transport's store (services/dds/dds_process.cc): which
/// samples of a step it keeps, whether they are all in, taking them as the step's inbox, and
/// writing a step's outputs. The world and the members use the same rules (docs/runtime.md,
/// "Lock-step" and "The loss rule").

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "services/dds/dds_transport.h"
#include "sim/component.h"
#include "sim/envelope.h"
#include "sim/lockstep.h"
#include "sim/mission_spec.h"
#include "sim/process_plan.h"

namespace vigil::ddsbus {

/// Whether a sample comes from a writer this process accepts (the world: the identity it admitted
/// the member with; a member: the world of its run).
using Accept = std::function<bool(const sim::Envelope&)>;

/// Seconds of the steady clock since `t` (the lock-step's waits and timeouts).
inline double SecondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

/// How long a reader waits for samples still missing once a loss was announced on vigil/Control.
/// A live writer repairs a dropped sample within a heartbeat period or two (100 ms); a writer that
/// died after its StepDone cannot, and its readers would otherwise wait runtime.step_timeout, miss
/// their own StepDones and be dropped in turn.
inline constexpr double kShortAfterLoss = 1.0;

/// Samples of `step` this process reads and keeps: from an accepted writer, not dropped by the
/// Clock of the step after (`next_clock`, null in free-running mode).
bool Keep(const sim::Envelope& e, const sim::ProcessHost& host, const sim::Clock* next_clock,
          const Accept& accept);

/// Kept samples of `step` per topic short of what `clock` (the Clock of step + 1) announces, as
/// text; empty when all are in. Under the transport's lock.
std::string ShortOf(Received& rx, std::uint64_t step, const sim::ProcessHost& host,
                    const sim::Clock& clock, const Accept& accept);

/// Waits until the samples of `step` that `clock` (the Clock of step + 1) announces are in. A
/// loss announced since the store held `notes_before` notes cuts the wait after kShortAfterLoss:
/// the reader goes on without the dead writer's undelivered samples (docs/runtime.md, "The loss
/// rule"). Returns what was still missing ("" when complete); `timed_out` says the wait ran out
/// (or `stop` was set).
std::string WaitForStep(DdsTransport& tr, std::uint64_t step, const sim::ProcessHost& host,
                        const sim::Clock& clock, const Accept& accept, double timeout,
                        std::size_t notes_before, bool* timed_out, const std::atomic<bool>* stop);

/// Takes the kept samples of every step up to `step` out of the store, in consumption order, and
/// marks older samples stale. Under the transport's lock.
std::vector<sim::Envelope> TakeUpTo(Received& rx, std::uint64_t step, const sim::ProcessHost& host,
                                    const sim::Clock* next_clock, const Accept& accept);

/// The accepted Clock of `step` in the store, or null. Under the transport's lock.
const sim::Clock* ClockOf(const Received& rx, std::uint64_t step, const Accept& accept);

/// Publishes `out`, storing as received what this process itself reads (DdsTransport::Loopback).
void PublishAll(DdsTransport& tr, const sim::ProcessHost& host,
                const std::vector<sim::Envelope>& out);

/// The step context of the step `clock` opens.
sim::StepContext ContextOf(const sim::Clock& clock, const sim::MissionSpec& spec);

/// A member's step: its outputs, then its StepDone. Writers publish synchronously: write() has
/// handed a sample to every matched reader's transport before it returns, so a member whose
/// StepDone reached the world has delivered its samples of the step (docs/runtime.md, "The loss
/// rule").
void MemberStep(DdsTransport& tr, sim::ProcessHost& host, const sim::StepContext& ctx,
                const std::vector<sim::Envelope>& inbox);

}  // namespace vigil::ddsbus
