#pragma once
/// \file
/// The processes `vigil launch` starts and watches: one `LaunchChild` per participant of the plan
/// that runs on this host, how it is spawned (its own process group, its log as stdout and
/// stderr, TZ=UTC), how it rejoins a running set, and how its end is described.

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/process_plan.h"

namespace vigil::cmd {

/// One process of the set, as the launcher sees it.
struct LaunchChild {
  std::string name;
  sim::Role role = sim::Role::kWorld;
  std::vector<std::string> argv;
  pid_t pid = -1;
  bool running = false;
  int status = 0;  ///< waitpid status once exited
  std::string log;
  bool expected_exit = false;  ///< killed by a scheduled crash, or dropped by the world
  int restarts = 0;
  bool stopped = false;             ///< SIGSTOPped by a pause fault
  std::int64_t killed_wall_ns = 0;  ///< when a scheduled crash's SIGKILL was sent
  std::chrono::steady_clock::time_point resume_at{};
};

/// The directory of the running executable (to find services/bin next to it).
std::string ExeDir();
/// argv joined by spaces, for processes.json and the manifest.
std::string CommandLine(const std::vector<std::string>& argv);
/// The last non-empty line of a log; when there is none, says so (and whether the disk is full).
std::string LastLine(const std::string& path);
/// The end reason a member's log gives for the run ("completed", ...; ddsbus::kRunEndedNote),
/// empty when it gives none.
std::string EndReasonInLog(const std::string& path);
/// "exit code N" or "killed by signal N".
std::string Describe(const LaunchChild& c);
/// Forks and executes `c.argv` with its log as stdout and stderr (appended when `append_log`).
void Spawn(LaunchChild& c, bool append_log = false);
/// The command line of a process that takes up its place in a running set (--join, --resume).
std::vector<std::string> RejoinArgv(const LaunchChild& c);
/// A run id no other run has: wall-clock nanoseconds, host name and pid.
std::string NewRunId();

/// CPU time and context switches of processes, from /proc (what a set costs per step).
struct ProcessCost {
  double cpu_seconds = 0.0;            ///< user + system
  std::uint64_t context_switches = 0;  ///< voluntary (wake-ups) + involuntary
  std::uint64_t voluntary = 0;         ///< voluntary switches: a thread blocked and was woken
};
/// The summed cost so far of the running children (a child that has exited counts nothing).
ProcessCost CostOf(const std::vector<LaunchChild>& children);

/// Participants on one host above which a set started without --discovery-server, --peers or
/// --only gets a Discovery Server of its own: simple discovery costs every participant an
/// announcement to every other one (and to every port of the initial peer range) twice a second,
/// which grows with the square of the set's size (docs/runtime.md, "Cost and scale").
inline constexpr std::size_t kOwnDiscoveryServerAbove = 32;
/// The profiles' maxInitialPeersRange: simple discovery on one host finds at most this many
/// participants (participant ids 0..63), so a bigger set must use a Discovery Server.
inline constexpr std::size_t kInitialPeersRange = 64;
/// `fast-discovery-server` (Debian's fastdds-tools) for a set's own Discovery Server on
/// 127.0.0.1:`port`, logging to `log`; its pid is set by Spawn. Throws cli::UsageError when the
/// program is not installed.
LaunchChild OwnDiscoveryServer(int port, const std::string& log);
/// Waits at most `seconds` until the log of the server spawned from OwnDiscoveryServer says it is
/// running; false if it did not. The set's processes start after it: a 101-process set whose
/// clients came up before their server lost endpoints in the server ("has no associated
/// participant. Skipping") and never started.
bool WaitForDiscoveryServer(const std::string& log, double seconds);
/// Waits at most `seconds` until the file `log` has a line containing `text`; false if not.
bool WaitForLogLine(const std::string& log, const std::string& text, double seconds);

/// The addresses of --peers (comma-separated IPv4 addresses); a UsageError names a bad one.
std::vector<std::string> ParsePeers(const std::string& text);

/// The participants of `plan` that `only` selects: a comma-separated list of participant names
/// ("world", "sensor/3", "agent/1") or roles ("sensor" = every sensor process). Empty = all.
/// Throws cli::UsageError naming an entry that matches nothing, with the plan's names.
std::vector<sim::ProcessSpec> SelectParticipants(const std::vector<sim::ProcessSpec>& plan,
                                                 const std::string& only);

}  // namespace vigil::cmd
