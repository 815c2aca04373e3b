#pragma once
/// \file
/// Ctrl-C for long sub-commands: while a ScopedInterrupt is alive, SIGINT and SIGTERM set a flag
/// instead of killing the process, and stop() yields a StopCondition on that flag, so a solver
/// returns its best answer so far and the command reports it and exits with kInterruptedExit.
/// A second signal, once the first has been seen, kills the process as usual (the default
/// action), so a solver that does not poll can still be stopped.
///
/// Signal handlers are process-wide: at most one ScopedInterrupt may be alive at a time.

#include <atomic>

#include "core/common/stop_condition.h"

namespace vigil {

/// Exit code of a command that was interrupted (128 + SIGINT, the shell's convention).
inline constexpr int kInterruptedExit = 130;

class ScopedInterrupt {
 public:
  /// Clears the flag and installs the handlers; the destructor restores the previous ones.
  ScopedInterrupt();
  ~ScopedInterrupt();
  ScopedInterrupt(const ScopedInterrupt&) = delete;
  ScopedInterrupt& operator=(const ScopedInterrupt&) = delete;

  /// Fires once a signal has arrived.
  StopCondition stop() const { return StopCondition::OnFlag(flag()); }
  /// The flag itself, for code that polls a flag (thread pools, sweeps).
  static const std::atomic<bool>* flag();
  /// True once a signal has arrived.
  bool interrupted() const { return flag()->load(); }

 private:
  void (*old_int_)(int);
  void (*old_term_)(int);
};

}  // namespace vigil
