// Preloaded (LD_PRELOAD) by deploy/sanitize.sh tsan into every process of the TSan job.
// clang 14's ThreadSanitizer does not intercept glibc's pthread_mutex_clocklock and
// pthread_cond_clockwait (glibc 2.30+), which libstdc++ uses for std::timed_mutex::try_lock_until
// and std::condition_variable::wait_until/wait_for on the steady clock, and which Fast DDS 2.9
// calls (`nm -D libfastrtps.so.2.9`). TSan then sees such a lock's unlock but not the lock: it
// reports "unlock of an unlocked mutex" and misses the order the mutex gives, so every access the
// mutex guards becomes a reported race. These two wrappers turn the calls into
// pthread_mutex_timedlock / pthread_cond_timedwait, which TSan intercepts, with the deadline
// converted to CLOCK_REALTIME (the clock of a default condition variable). Built by the script,
// not by CMake; never part of a normal build.
#include <pthread.h>
#include <time.h>

namespace {
constexpr long long kNs = 1000000000LL;

timespec ToRealtime(clockid_t clock, const timespec* abs) {
  if (clock == CLOCK_REALTIME) return *abs;
  timespec now_clock{}, now_real{};
  clock_gettime(clock, &now_clock);
  clock_gettime(CLOCK_REALTIME, &now_real);
  const long long left = (static_cast<long long>(abs->tv_sec) - now_clock.tv_sec) * kNs +
                         (abs->tv_nsec - now_clock.tv_nsec);
  const long long real = static_cast<long long>(now_real.tv_sec) * kNs + now_real.tv_nsec + left;
  timespec out{};
  out.tv_sec = static_cast<time_t>(real / kNs);
  out.tv_nsec = static_cast<long>(real % kNs);
  return out;
}
}  // namespace

extern "C" int pthread_mutex_clocklock(pthread_mutex_t* mutex, clockid_t clock,
                                       const timespec* abstime) {
  const timespec real = ToRealtime(clock, abstime);
  return pthread_mutex_timedlock(mutex, &real);
}

extern "C" int pthread_cond_clockwait(pthread_cond_t* cond, pthread_mutex_t* mutex, clockid_t clock,
                                      const timespec* abstime) {
  const timespec real = ToRealtime(clock, abstime);
  return pthread_cond_timedwait(cond, mutex, &real);
}
