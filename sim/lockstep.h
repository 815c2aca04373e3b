#pragma once
/// \file
/// The one lock-step scheduler of the runtime: membership, the counts each Clock announces, the
/// rule for a lost member, joins, scheduled faults and why a run ends. The in-process runner
/// (sim/in_process_runner.cc) and the DDS world (services/dds/dds_process.cc) both drive it, so
/// every rule below is written once and a fault replayed in one process gives the samples the DDS
/// process set gives (docs/runtime.md, "Membership, loss and faults").
///
/// The loss rule. A member is lost during the open step k (its process died, it left, it missed
/// StepDone{k} for runtime.step_timeout, or a scheduled crash at k). Then its samples stamped k are
/// dropped by every reader, and it is a member no more: Clock{k+1}.dropped names it, and
/// Clock{k+1}.expected counts only the kept members' samples. A member whose StepDone{k} is in
/// when the step closes keeps its samples of k (a member writes its StepDone last, and writers
/// publish synchronously: each sample was handed to every matched reader before the StepDone was
/// written).
/// A scheduled crash at k drops the member's samples of k even when its StepDone{k} came in: the
/// schedule, not the timing of the kill, decides, so DDS and in-process runs agree.
///
/// Policies by role: an agent or sensor is dropped and the run goes on; the planner too (agents
/// fail over to decentralized decisions where the mission has them); the logger is not dropped:
/// the world holds the step open until a new logger reports it (runtime.logger_grace); the world
/// itself cannot be lost (its loss ends the run, every member sees its Clock stop).

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "sim/envelope.h"
#include "sim/mission_spec.h"
#include "sim/process_plan.h"

namespace vigil::sim {

/// Why a run ended (Clock.end_reason and RecordingEnd.reason carry EndReasonText()).
enum class EndReason {
  kCompleted,    ///< every step ran
  kInterrupted,  ///< SIGINT/SIGTERM (or a cancel flag)
  kLoggerLost,   ///< no logger came back within runtime.logger_grace
  kFailed,       ///< the set could not go on (e.g. a step no member can finish)
};
const char* EndReasonText(EndReason r);

/// The fault schedule sorted by step (stable: entries of one step keep their order).
void SortFaults(std::vector<FaultSpec>* faults);
/// Checks the schedule against the plan: known participants, never the world, a restart only
/// after a crash, a start only before anything else, no pause of `step_timeout` or more.
Validation ValidateFaults(const MissionSpec& spec);
/// Parses "STEP:PARTICIPANT:KIND[:SECONDS]" (`--fault 200:agent/2:crash`); nullopt + `why`.
std::optional<FaultSpec> ParseFault(const std::string& text, std::string* why);

/// Adds a comma-separated list of faults (`--fault 200:agent/2:crash,350:agent/2:restart`) to
/// spec->runtime.faults, sorted; false + `why` on a malformed entry (Validate() checks the rest).
bool AddFaults(const std::string& list, MissionSpec* spec, std::string* why);

/// The reader's half of the loss rule: true when `e` must be dropped because its source was lost
/// during the step it is stamped with (`clock` is the Clock of the step after it).
bool DroppedBy(const Clock& clock, const Envelope& e);

/// The agent id of a process name "agent/ID", if it is one.
std::optional<std::uint32_t> AgentIdOf(const std::string& name);

/// How a member stands in the open step.
enum class MemberState { kActive, kAbsent };

class Lockstep {
 public:
  /// Members: every plan entry but the world; those with a "start" fault are absent until then.
  explicit Lockstep(const MissionSpec& spec);

  const std::vector<ProcessSpec>& plan() const { return plan_; }
  /// Step of the open (last opened) step; meaningful after the first OpenStep.
  std::uint64_t step() const { return step_; }
  bool IsActive(const std::string& name) const;
  /// Active members (sorted).
  std::vector<std::string> Active() const;

  /// Members that must be present before the next step opens: a scheduled restart or start at
  /// that step (the world holds until each is ready; in one process they always are).
  std::vector<std::string> JoinsDue() const;
  /// A member (re)joins at the next step boundary (a scheduled join, or a respawned process).
  /// Ignored for an active member. Returns false when `name` is not in the plan.
  bool RequestJoin(const std::string& name);
  /// Members whose join was requested and that the next OpenStep admits (sorted): over DDS the
  /// world first makes sure they and the active members matched (services/dds/join_handshake.h).
  std::vector<std::string> JoinRequests() const {
    return {join_requests_.begin(), join_requests_.end()};
  }

  /// Opens the next step and returns its Clock: expected counts of the kept samples of the step
  /// before, who was dropped, who joins (with the agents' last states). `end` set => final.
  Clock OpenStep(std::optional<EndReason> end);

  /// Crashes the schedule puts at the open step (the in-process runner applies them itself; the
  /// DDS world drops these members whatever their StepDone says).
  std::vector<std::string> CrashesNow() const;
  /// Crashes the schedule puts at `step` (the DDS world takes no step boundary in a listener
  /// thread before one: services/dds/listener_steps.h).
  std::vector<std::string> CrashesAt(std::uint64_t step) const;

  /// The world's own samples of the open step (all kept).
  void AddWorldOutputs(const std::vector<Envelope>& out);
  /// What the world consumed (its inbox): the last AgentState of each agent, for resumes.
  void ObserveInbox(std::span<const Envelope> inbox);
  /// A StepDone for the open step; ignored from non-members, other steps, or a member that is
  /// scheduled to crash now. Returns true when it counted.
  bool Report(const StepDone& done);
  /// A member is lost during the open step (`why` for logs). The logger is held, not dropped.
  void Lose(const std::string& name, const std::string& why);
  /// Every active member reported (and no logger is missing).
  bool Complete() const;
  /// Active members whose StepDone of the open step is missing.
  std::vector<std::string> Pending() const;
  /// The logger was lost and none reported since: the world must not close the step.
  bool LoggerMissing() const { return logger_missing_; }
  /// Losses so far: "agent/2 at step 200 (crash)".
  const std::vector<std::string>& LossLog() const { return loss_log_; }

 private:
  void CountActive();

  const MissionSpec& spec_;
  std::vector<ProcessSpec> plan_;
  std::string logger_;
  std::map<std::string, MemberState> members_;
  std::size_t active_ = 0;  ///< members_ in kActive (CountActive, after every change of members_)
  std::set<std::string> join_requests_;
  std::uint64_t step_ = 0;
  bool opened_ = false;
  TopicCounts counts_{};                  ///< kept samples of the open step
  std::map<std::string, StepDone> done_;  ///< StepDone of the open step, by member
  std::set<std::string> lost_now_;        ///< lost during the open step
  bool logger_missing_ = false;
  std::map<std::uint32_t, AgentState> last_state_;
  std::vector<std::string> loss_log_;
};

}  // namespace vigil::sim
