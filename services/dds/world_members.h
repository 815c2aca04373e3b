#pragma once
/// \file
/// The world's side of membership over DDS (services/dds/dds_process.cc drives it): which DDS
/// identity each member was admitted with, and the events (deaths reported by vigil launch,
/// departures, step timeouts, returns) that the scheduler (sim/lockstep.h) turns into losses and
/// joins. docs/runtime.md, "Membership, loss and faults".

#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <spdlog/spdlog.h>

#include "core/common/field_error.h"
#include "services/dds/dds_transport.h"
#include "sim/envelope.h"
#include "sim/lockstep.h"

namespace vigil::ddsbus {

/// The world's side of membership over DDS: which identity each member was admitted with, and the
/// events (deaths, departures, timeouts, returns) that the scheduler turns into losses and joins.
class WorldMembers {
 public:
  WorldMembers(sim::Lockstep& sched, DdsTransport& tr, std::string run_id,
               const sim::RuntimeSpec& runtime)
      : sched_(sched), tr_(tr), run_id_(std::move(run_id)), runtime_(runtime) {}

  /// Binds every active member to the identity of its ready announcement (start-up).
  void BindAll(Received& rx) {
    for (const auto& n : sched_.Active()) Bind(n, rx.ready.at(n));
  }
  /// A member that announced ready with a new identity while it is not active (restarted,
  /// respawned, late) or while the logger is missing.
  bool Returned(Received& rx, const std::string& name) const {
    const auto r = rx.ready.find(name);
    if (r == rx.ready.end() || retired_.count(r->second.origin)) return false;
    const auto b = bound_.find(name);
    return b == bound_.end() || b->second.origin != r->second.origin;
  }
  /// The DDS identity `name` was admitted with ("" when none).
  std::string OriginOf(const std::string& name) const {
    const auto b = bound_.find(name);
    return b == bound_.end() ? "" : b->second.origin;
  }
  void Bind(const std::string& name, const ReadyNote& note) {
    absorbed_ = 0;
    ++changes_;
    bound_[name] = note;
    origins_[note.origin] = Identity{name, std::numeric_limits<std::uint64_t>::max()};
  }
  /// A member lost by the schedule (a crash at the open step): its identity is retired, so that
  /// nothing it still sends counts, and members stop waiting for its acknowledgements.
  void Crashed(const std::string& name) {
    Retire(name);
    tr_.PublishControl(ControlNote{run_id_, name, kLostEvent, "fault: crash", "", 0});
  }
  /// The writer of `e` is the member we admitted under its source name (or ourselves).
  bool Accepts(const sim::Envelope& e) const {
    if (e.source == "world") return e.origin == tr_.Origin();
    const auto o = origins_.find(e.origin);
    return o != origins_.end() && o->second.name == e.source && e.step < o->second.until;
  }

  /// Folds what arrived into the open step: StepDones, returns of lost members, and deaths
  /// reported by the launcher or departures, which it keeps for ApplyLosses. Call under the
  /// transport lock (it calls nothing of Fast DDS); true when losses wait to be applied.
  bool Absorb(Received& rx, std::uint64_t step) {
    // It runs at every sample (DdsTransport::Wait's condition): each sample of the step is looked
    // at once, not again at every later one (all of them again after a Bind, which may accept
    // what arrived before it).
    if (step != absorbed_step_) absorbed_step_ = step, absorbed_ = 0;
    if (const auto it = rx.by_step.find(step); it != rx.by_step.end()) {
      if (absorbed_ > it->second.size()) absorbed_ = 0;
      for (; absorbed_ < it->second.size(); ++absorbed_) {
        const auto& e = it->second[absorbed_];
        if (const auto* d = std::get_if<sim::StepDone>(&e.payload); d && Accepts(e))
          sched_.Report(*d);
      }
    }
    for (; notes_seen_ < rx.notes.size(); ++notes_seen_) {
      const auto& n = rx.notes[notes_seen_];
      if (n.run_id != run_id_ || n.event != kDiedEvent) continue;
      spdlog::info(
          "{}", n.participant + " died (" + n.detail + "); known " +
                    PrintNumber(
                        std::round(static_cast<double>(sim::WallNanos() - n.wall_ns) / 1e4) / 100) +
                    " ms after");
      losses_.emplace_back(n.participant, n.detail);
    }
    for (const auto& [name, b] : bound_)
      if (const auto g = rx.gone.find(b.origin); g != rx.gone.end())
        losses_.emplace_back(name, g->second);
    // Returns: only a new ready announcement, a new step or a loss can change what this finds,
    // so it looks once per step, not at every sample (quadratic in the members at 51 processes).
    const auto returns_key = std::make_tuple(rx.ready_count, step, sched_.LossLog().size(),
                                             sched_.LoggerMissing(), changes_);
    if (returns_key == returns_seen_) return !losses_.empty();
    returns_seen_ = returns_key;
    for (const auto& p : sched_.plan())
      if (p.role != sim::Role::kWorld &&
          (!sched_.IsActive(p.name) || (p.role == sim::Role::kLogger && sched_.LoggerMissing())) &&
          Returned(rx, p.name) && !Scheduled(p.name, step)) {
        Bind(p.name, rx.ready.at(p.name));
        sched_.RequestJoin(p.name);
        spdlog::info("{}", p.name + " is back (respawned): it joins at the next step");
      }
    return !losses_.empty();
  }
  /// Applies the losses Absorb found (publishes on vigil/Control: never under the lock).
  void ApplyLosses() {
    auto pending = std::move(losses_);
    losses_.clear();
    for (const auto& [name, why] : pending) Lose(name, why);
  }
  /// Members still missing after the step timeout are lost.
  void Timeouts(double seconds_open) {
    if (seconds_open < runtime_.step_timeout) return;
    for (const auto& n : sched_.Pending())
      if (sched_.IsActive(n))
        Lose(n, "no StepDone within " + PrintNumber(runtime_.step_timeout) + " s");
  }
  void Lose(const std::string& name, const std::string& why) {
    if (!sched_.IsActive(name) || !bound_.count(name)) return;
    const auto before = sched_.LossLog().size();
    sched_.Lose(name, why);
    if (sched_.LossLog().size() == before) return;
    Retire(name);
    spdlog::info("{}", "lost " + sched_.LossLog().back());
    // Members waiting for this member's acknowledgements stop waiting.
    tr_.PublishControl(ControlNote{run_id_, name, kLostEvent, why, "", 0});
  }

 private:
  // A scheduled restart/start is admitted at its own step boundary (JoinsDue), not earlier.
  bool Scheduled(const std::string& name, std::uint64_t step) const {
    if (name == "logger") return false;  // a logger is taken back at once (the world holds for it)
    for (const auto& f : runtime_.faults)
      if (f.participant == name && f.step > step &&
          (f.kind == sim::FaultKind::kRestart || f.kind == sim::FaultKind::kStart))
        return true;
    return false;
  }
  // Samples stamped from the open step on no longer count (those before were committed).
  void Retire(const std::string& name) {
    const auto b = bound_.find(name);
    if (b == bound_.end()) return;
    ++changes_;
    retired_.insert(b->second.origin);
    origins_[b->second.origin].until = sched_.step();
    bound_.erase(b);
  }
  struct Identity {
    std::string name;
    std::uint64_t until;  ///< samples stamped before this step are this member's
  };
  sim::Lockstep& sched_;
  DdsTransport& tr_;
  std::string run_id_;
  const sim::RuntimeSpec& runtime_;
  std::map<std::string, ReadyNote> bound_;
  std::set<std::string> retired_;
  std::map<std::string, Identity> origins_;  ///< every identity admitted, by origin
  std::size_t notes_seen_ = 0;
  std::uint64_t absorbed_step_ = std::numeric_limits<std::uint64_t>::max();
  std::size_t absorbed_ = 0;  ///< samples of absorbed_step_ already looked at
  std::vector<std::pair<std::string, std::string>> losses_;
  std::uint64_t changes_ = 0;  ///< Binds and Retires so far
  /// What the last look for returns saw (Absorb): ready announcements, step, losses, whether the
  /// logger was missing, changes_.
  std::tuple<std::uint64_t, std::uint64_t, std::size_t, bool, std::uint64_t> returns_seen_{
      ~std::uint64_t{0}, 0, 0, false, 0};
};

}  // namespace vigil::ddsbus
