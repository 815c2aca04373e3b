#include "services/os/scoped_interrupt.h"

#include <csignal>
#include <stdexcept>

namespace vigil {
namespace {

std::atomic<bool> g_interrupted{false};
std::atomic<bool> g_active{false};
std::atomic<bool> g_second_kills{true};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");

extern "C" void OnInterrupt(int signal_number) {
  g_interrupted.store(true);
  // The next signal takes the default action when asked: a second Ctrl-C kills a process that no
  // longer polls. signal() is async-signal-safe.
  if (g_second_kills.load()) std::signal(signal_number, SIG_DFL);
}

}  // namespace

ScopedInterrupt::ScopedInterrupt(Second second) {
  if (g_active.exchange(true)) throw std::logic_error("two ScopedInterrupt alive at once");
  g_interrupted.store(false);
  g_second_kills.store(second == Second::kKills);
  old_int_ = std::signal(SIGINT, OnInterrupt);
  old_term_ = std::signal(SIGTERM, OnInterrupt);
}

ScopedInterrupt::~ScopedInterrupt() {
  std::signal(SIGINT, old_int_);
  std::signal(SIGTERM, old_term_);
  g_active.store(false);
}

const std::atomic<bool>* ScopedInterrupt::flag() { return &g_interrupted; }

}  // namespace vigil
