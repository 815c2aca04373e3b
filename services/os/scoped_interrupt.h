#pragma once
/// \file
/// Ctrl-C for long work: while a ScopedInterrupt is alive, SIGINT and SIGTERM set a flag instead
/// of killing the process, and stop() yields a StopCondition on that flag, so a solver returns its
/// best answer so far, a process set ends its run cleanly, and the command reports what it has and
/// exits with kInterruptedExit. Used by every `vigil` sub-command and every DDS process, so Ctrl-C
/// means the same everywhere.
///
/// Signal handlers are process-wide: at most one ScopedInterrupt may be alive at a time.

#include <atomic>

#include "core/common/stop_condition.h"

namespace vigil {

/// Exit code of a command that was interrupted (128 + SIGINT, the shell's convention).
inline constexpr int kInterruptedExit = 130;

class ScopedInterrupt {
 public:
  /// What a second signal does once the first has been seen.
  enum class Second {
    kKills,   ///< the default action: a solver that no longer polls can still be stopped
    kIgnored  ///< still only the flag: for a process that must clean up (the launcher reaps its
              ///< children; a DDS process leaves the domain), whose loops all poll the flag
  };
  /// Clears the flag and installs the handlers; the destructor restores the previous ones.
  explicit ScopedInterrupt(Second second = Second::kKills);
  ~ScopedInterrupt();
  ScopedInterrupt(const ScopedInterrupt&) = delete;
  ScopedInterrupt& operator=(const ScopedInterrupt&) = delete;

  /// Fires once a signal has arrived.
  StopCondition stop() const { return StopCondition::OnFlag(flag()); }
  /// The flag itself, for code that polls a flag (thread pools, sweeps, the lock-step loops).
  static const std::atomic<bool>* flag();
  /// True once a signal has arrived.
  bool interrupted() const { return flag()->load(); }

 private:
  void (*old_int_)(int);
  void (*old_term_)(int);
};

}  // namespace vigil
