#include "sim/lockstep.h"

#include <algorithm>
#include <cstdlib>

namespace vigil::sim {

const char* EndReasonText(EndReason r) {
  switch (r) {
    case EndReason::kCompleted:
      return "completed";
    case EndReason::kInterrupted:
      return "interrupted";
    case EndReason::kLoggerLost:
      return "logger lost";
    case EndReason::kFailed:
      return "failed";
  }
  return "?";
}

void SortFaults(std::vector<FaultSpec>* faults) {
  std::stable_sort(faults->begin(), faults->end(),
                   [](const FaultSpec& a, const FaultSpec& b) { return a.step < b.step; });
}

Validation ValidateFaults(const MissionSpec& spec) {
  std::map<std::string, Role> roles;
  for (const auto& p : PlanProcesses(spec)) roles[p.name] = p.role;
  std::map<std::string, bool> alive;  // by participant: running after the faults so far
  for (const auto& [name, role] : roles) alive[name] = true;
  for (const auto& f : spec.runtime.faults)
    if (f.kind == FaultKind::kStart) alive[f.participant] = false;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < spec.runtime.faults.size(); ++i) {
    const auto& f = spec.runtime.faults[i];
    auto at = [&](const char* member) { return FieldPath("runtime.faults", i, member); };
    const auto r = roles.find(f.participant);
    if (r == roles.end()) {
      std::string names;
      for (const auto& [n, role] : roles)
        if (role != Role::kWorld) names += (names.empty() ? "" : ", ") + n;
      return FieldError{at("participant"), "a participant of the plan (" + names + ")",
                        "\"" + f.participant + "\""};
    }
    if (r->second == Role::kWorld)
      return FieldError{at("participant"), "any participant but the world (its loss ends a run)",
                        "\"world\""};
    if (f.step > spec.Steps())
      return FieldError{at("step"), "a step of the run (0.." + std::to_string(spec.Steps()) + ")",
                        std::to_string(f.step)};
    const bool first = seen.insert(f.participant).second;
    bool& up = alive[f.participant];
    switch (f.kind) {
      case FaultKind::kCrash:
        if (!up) return FieldError{at("kind"), "a crash of a running participant", "crash"};
        up = false;
        break;
      case FaultKind::kRestart:
        if (up)
          return FieldError{at("kind"), "a restart after a crash of " + f.participant, "restart"};
        if (r->second == Role::kPlanner)
          return FieldError{at("kind"),
                            "no restart of the planner (agents fly decentralized after its loss)",
                            "restart"};
        up = true;
        break;
      case FaultKind::kStart:
        if (!first)
          return FieldError{at("kind"), "start as the first fault of " + f.participant, "start"};
        if (r->second != Role::kAgent && r->second != Role::kSensor)
          return FieldError{at("kind"), "a late start of an agent or sensor only", "start"};
        if (f.step == 0) return FieldError{at("step"), "a step >= 1 for a late start", "0"};
        up = true;
        break;
      case FaultKind::kPause:
        if (!up) return FieldError{at("kind"), "a pause of a running participant", "pause"};
        if (!(f.seconds > 0) || f.seconds >= spec.runtime.step_timeout)
          return FieldError{at("seconds"),
                            "a pause of > 0 and < runtime.step_timeout (" +
                                PrintNumber(spec.runtime.step_timeout) +
                                ") seconds (a longer one is a loss: use crash)",
                            PrintNumber(f.seconds)};
        break;
    }
  }
  return std::nullopt;
}

std::optional<FaultSpec> ParseFault(const std::string& text, std::string* why) {
  std::vector<std::string> parts;
  std::size_t from = 0;
  for (;;) {
    const auto colon = text.find(':', from);
    parts.push_back(text.substr(from, colon - from));
    if (colon == std::string::npos) break;
    from = colon + 1;
  }
  FaultSpec f;
  char* end = nullptr;
  if (parts.size() < 3 || parts.size() > 4 || parts[0].empty() ||
      (f.step = std::strtoull(parts[0].c_str(), &end, 10), *end != '\0') || parts[1].empty() ||
      !ParseFaultKind(parts[2], &f.kind)) {
    *why =
        "expected STEP:PARTICIPANT:KIND[:SECONDS] with KIND crash, restart, start or pause "
        "(e.g. 200:agent/2:crash, 600:sensor/3:pause:1.5), got \"" +
        text + "\"";
    return std::nullopt;
  }
  f.participant = parts[1];
  if (parts.size() == 4) {
    f.seconds = std::strtod(parts[3].c_str(), &end);
    if (*end != '\0') {
      *why = "SECONDS of \"" + text + "\" is not a number";
      return std::nullopt;
    }
  }
  return f;
}

bool AddFaults(const std::string& list, MissionSpec* spec, std::string* why) {
  std::size_t from = 0;
  while (from <= list.size() && !list.empty()) {
    const auto comma = list.find(',', from);
    const auto f = ParseFault(list.substr(from, comma - from), why);
    if (!f) return false;
    spec->runtime.faults.push_back(*f);
    if (comma == std::string::npos) break;
    from = comma + 1;
  }
  SortFaults(&spec->runtime.faults);
  return true;
}

bool DroppedBy(const Clock& clock, const Envelope& e) {
  if (clock.dropped.empty() || e.step + 1 != clock.step) return false;
  return std::binary_search(clock.dropped.begin(), clock.dropped.end(), e.source);
}

std::optional<std::uint32_t> AgentIdOf(const std::string& name) {
  if (name.rfind("agent/", 0) != 0) return std::nullopt;
  char* end = nullptr;
  const unsigned long id = std::strtoul(name.c_str() + 6, &end, 10);
  if (end == name.c_str() + 6 || *end != '\0') return std::nullopt;
  return static_cast<std::uint32_t>(id);
}

Lockstep::Lockstep(const MissionSpec& spec) : spec_(spec), plan_(PlanProcesses(spec)) {
  for (const auto& p : plan_) {
    if (p.role == Role::kWorld) continue;
    if (p.role == Role::kLogger) logger_ = p.name;
    members_[p.name] = MemberState::kActive;
  }
  for (const auto& f : spec.runtime.faults)
    if (f.kind == FaultKind::kStart) members_[f.participant] = MemberState::kAbsent;
  CountActive();
}

void Lockstep::CountActive() {
  active_ =
      static_cast<std::size_t>(std::count_if(members_.begin(), members_.end(), [](const auto& m) {
        return m.second == MemberState::kActive;
      }));
}

bool Lockstep::IsActive(const std::string& name) const {
  const auto it = members_.find(name);
  return it != members_.end() && it->second == MemberState::kActive;
}

std::vector<std::string> Lockstep::Active() const {
  std::vector<std::string> v;
  for (const auto& [name, st] : members_)
    if (st == MemberState::kActive) v.push_back(name);
  return v;
}

std::vector<std::string> Lockstep::JoinsDue() const {
  const std::uint64_t next = opened_ ? step_ + 1 : 0;
  std::vector<std::string> v;
  for (const auto& f : spec_.runtime.faults)
    if (f.step == next && (f.kind == FaultKind::kRestart || f.kind == FaultKind::kStart) &&
        f.participant != logger_)
      v.push_back(f.participant);
  return v;
}

bool Lockstep::RequestJoin(const std::string& name) {
  if (!members_.count(name)) return false;
  if (name == logger_) return true;  // a logger rejoins by reporting (see Report)
  if (!IsActive(name)) join_requests_.insert(name);
  return true;
}

Clock Lockstep::OpenStep(std::optional<EndReason> end) {
  Clock c;
  c.step = opened_ ? step_ + 1 : 0;
  c.time = static_cast<double>(c.step) * spec_.runtime.step;
  c.final = end.has_value();
  if (end) c.end_reason = EndReasonText(*end);
  if (opened_) {
    c.expected = counts_;
    for (const auto& [name, d] : done_)
      if (!lost_now_.count(name))
        for (int t = 0; t < kTopicCount; ++t) c.expected[t] += d.published[t];
    c.dropped.assign(lost_now_.begin(), lost_now_.end());
    for (const auto& n : c.dropped) members_[n] = MemberState::kAbsent;
  }
  if (!c.final) {
    for (const auto& n : join_requests_) {
      members_[n] = MemberState::kActive;
      c.joined.push_back(n);
      if (const auto id = AgentIdOf(n)) {
        const auto it = last_state_.find(*id);
        if (it != last_state_.end()) c.resume.push_back(it->second);
      }
    }
    join_requests_.clear();
  }
  step_ = c.step;
  opened_ = true;
  counts_ = {};
  ++counts_[static_cast<int>(Topic::kClock)];
  done_.clear();
  lost_now_.clear();
  CountActive();
  for (const auto& n : CrashesNow()) Lose(n, "fault: crash at step " + std::to_string(step_));
  return c;
}

std::vector<std::string> Lockstep::CrashesNow() const { return CrashesAt(step_); }

std::vector<std::string> Lockstep::CrashesAt(std::uint64_t step) const {
  std::vector<std::string> v;
  for (const auto& f : spec_.runtime.faults)
    if (f.step == step && f.kind == FaultKind::kCrash) v.push_back(f.participant);
  return v;
}

void Lockstep::AddWorldOutputs(const std::vector<Envelope>& out) {
  for (const auto& e : out) ++counts_[static_cast<int>(e.topic())];
}

void Lockstep::ObserveInbox(std::span<const Envelope> inbox) {
  for (const auto& e : inbox)
    if (const auto* s = std::get_if<AgentState>(&e.payload)) {
      auto& last = last_state_[s->agent] = *s;
      last.command_latency_ns = 0;  // a wall-clock measurement, not part of the state
    }
}

bool Lockstep::Report(const StepDone& done) {
  if (done.step != step_ || !members_.count(done.participant)) return false;
  if (done.participant == logger_ && logger_missing_) {
    logger_missing_ = false;  // a new logger caught up and reports the open step
    done_[done.participant] = done;
    return true;
  }
  if (!IsActive(done.participant) || lost_now_.count(done.participant)) return false;
  done_[done.participant] = done;
  return true;
}

void Lockstep::Lose(const std::string& name, const std::string& why) {
  if (name == logger_) {
    if (!logger_missing_)
      loss_log_.push_back(name + " at step " + std::to_string(step_) + " (" + why +
                          "; the world holds the clock for a logger)");
    logger_missing_ = true;
    done_.erase(name);
    return;
  }
  if (!IsActive(name) || lost_now_.count(name)) return;
  lost_now_.insert(name);
  done_.erase(name);
  loss_log_.push_back(name + " at step " + std::to_string(step_) + " (" + why + ")");
}

bool Lockstep::Complete() const {
  // done_ holds active members not lost in the open step only (Report, Lose), and lost_now_
  // active members only (Lose): so the counts decide. The world asks at every sample it stores.
  return !logger_missing_ && done_.size() + lost_now_.size() == active_;
}

std::vector<std::string> Lockstep::Pending() const {
  std::vector<std::string> v;
  for (const auto& [name, st] : members_)
    if (st == MemberState::kActive && !lost_now_.count(name) && !done_.count(name))
      v.push_back(name);
  if (logger_missing_ && std::find(v.begin(), v.end(), logger_) == v.end()) v.push_back(logger_);
  return v;
}

}  // namespace vigil::sim
