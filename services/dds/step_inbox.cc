#include "services/dds/step_inbox.h"

#include <algorithm>
#include <chrono>

#include <spdlog/spdlog.h>

namespace vigil::ddsbus {

bool Keep(const sim::Envelope& e, const sim::ProcessHost& host, const sim::Clock* next_clock,
          const Accept& accept) {
  return host.Subscribes(e.topic()) && accept(e) &&
         (next_clock == nullptr || !sim::DroppedBy(*next_clock, e));
}

std::string ShortOf(Received& rx, std::uint64_t step, const sim::ProcessHost& host,
                    const sim::Clock& clock, const Accept& accept) {
  sim::TopicCounts have{};
  const auto it = rx.by_step.find(step);
  if (it != rx.by_step.end())
    for (const auto& e : it->second)
      if (Keep(e, host, &clock, accept)) ++have[static_cast<int>(e.topic())];
  std::string short_of;
  for (int t = 0; t < sim::kTopicCount; ++t)
    if (host.Subscribes(static_cast<sim::Topic>(t)) && have[t] < clock.expected[t])
      short_of += std::string(" ") + sim::TopicName(static_cast<sim::Topic>(t)) + " " +
                  std::to_string(have[t]) + "/" + std::to_string(clock.expected[t]);
  return short_of;
}

std::string WaitForStep(DdsTransport& tr, std::uint64_t step, const sim::ProcessHost& host,
                        const sim::Clock& clock, const Accept& accept, double timeout,
                        std::size_t notes_before, bool* timed_out, const std::atomic<bool>* stop) {
  const auto start = std::chrono::steady_clock::now();
  std::string short_of;
  bool cut = false;
  const bool complete = tr.Wait(
      [&](Received& rx) {
        short_of = ShortOf(rx, step, host, clock, accept);
        cut = !short_of.empty() && rx.notes.size() > notes_before &&
              SecondsSince(start) >= kShortAfterLoss;
        return short_of.empty() || cut;
      },
      timeout, stop);
  *timed_out = !complete;
  if (cut)
    spdlog::warn("step {}: going on without samples of a lost participant:{}", step, short_of);
  return short_of;
}

std::vector<sim::Envelope> TakeUpTo(Received& rx, std::uint64_t step, const sim::ProcessHost& host,
                                    const sim::Clock* next_clock, const Accept& accept) {
  std::vector<sim::Envelope> inbox;
  while (!rx.by_step.empty() && rx.by_step.begin()->first <= step) {
    for (auto& e : rx.by_step.begin()->second)
      if (Keep(e, host, rx.by_step.begin()->first == step ? next_clock : nullptr, accept))
        inbox.push_back(std::move(e));
    rx.by_step.erase(rx.by_step.begin());
  }
  rx.floor = std::max(rx.floor, step + 1);
  std::stable_sort(inbox.begin(), inbox.end(), [](const sim::Envelope& a, const sim::Envelope& b) {
    return a.step != b.step ? a.step < b.step : sim::ConsumeOrder(a, b);
  });
  return inbox;
}

void PublishAll(DdsTransport& tr, const sim::ProcessHost& host,
                const std::vector<sim::Envelope>& out) {
  for (const auto& e : out) {
    tr.Publish(e);
    if (host.Subscribes(e.topic())) tr.Loopback(e);
  }
}

sim::StepContext ContextOf(const sim::Clock& clock, const sim::MissionSpec& spec) {
  sim::StepContext ctx{clock.step, clock.time, spec.runtime.step, clock.final, clock.end_reason};
  ctx.dropped = clock.dropped;
  ctx.joined = clock.joined;
  ctx.resume = clock.resume;
  return ctx;
}

void MemberStep(DdsTransport& tr, sim::ProcessHost& host, const sim::StepContext& ctx,
                const std::vector<sim::Envelope>& inbox) {
  auto out = host.Step(ctx, inbox);
  sim::Envelope done = out.back();
  out.pop_back();
  PublishAll(tr, host, out);
  PublishAll(tr, host, {done});
}

const sim::Clock* ClockOf(const Received& rx, std::uint64_t step, const Accept& accept) {
  const auto it = rx.by_step.find(step);
  if (it == rx.by_step.end()) return nullptr;
  for (const auto& e : it->second)
    if (const auto* c = std::get_if<sim::Clock>(&e.payload); c && c->step == step && accept(e))
      return c;
  return nullptr;
}

}  // namespace vigil::ddsbus
