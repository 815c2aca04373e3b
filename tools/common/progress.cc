#include "tools/common/progress.h"

#include <unistd.h>
#include <cstdio>

namespace vigil {

Progress::Progress(std::string label, std::uint64_t total, bool quiet)
    : label_(std::move(label)), total_(total), quiet_(quiet), tty_(::isatty(2) != 0) {
  start_ = last_print_ = std::chrono::steady_clock::now();
}

Progress::~Progress() { Finish(); }

double Progress::ElapsedSeconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::Add(std::uint64_t n) {
  done_.fetch_add(n);
  if (quiet_) return;
  std::lock_guard<std::mutex> lock(mu_);
  const auto now = std::chrono::steady_clock::now();
  if (tty_) {
    if (now - last_print_ > std::chrono::milliseconds(200)) {
      last_print_ = now;
      Print(false);
    }
  } else if (total_ > 0 && now - start_ > std::chrono::seconds(1)) {
    // Off a terminal, work that ends within a second prints nothing; longer work a line per 10 %.
    const int decile = static_cast<int>(10 * done_.load() / total_);
    if (decile > last_decile_) {
      last_decile_ = decile;
      Print(false);
    }
  }
}

void Progress::Print(bool final) {
  const double secs = ElapsedSeconds();
  const std::uint64_t d = done_.load();
  const double rate = secs > 0 ? static_cast<double>(d) / secs : 0.0;
  char line[256];
  if (total_ > 0) {
    const double frac = static_cast<double>(d) / static_cast<double>(total_);
    const double eta = rate > 0 ? static_cast<double>(total_ - std::min(d, total_)) / rate : 0.0;
    std::snprintf(line, sizeof line, "%s %llu/%llu (%3.0f%%) %.1f/s elapsed %.1fs ETA %.1fs",
                  label_.c_str(), static_cast<unsigned long long>(d),
                  static_cast<unsigned long long>(total_), 100 * frac, rate, secs,
                  final ? 0.0 : eta);
  } else {
    std::snprintf(line, sizeof line, "%s %llu done %.1f/s elapsed %.1fs", label_.c_str(),
                  static_cast<unsigned long long>(d), rate, secs);
  }
  std::fprintf(stderr, tty_ ? "\r%s\033[K%s" : "%s%s\n", line, (tty_ && final) ? "\n" : "");
  std::fflush(stderr);
}

void Progress::Finish() {
  if (quiet_) return;
  std::lock_guard<std::mutex> lock(mu_);
  if (finished_) return;
  finished_ = true;
  // The closing line repeats the last one when nothing happened since; and short silent work
  // (off a terminal, under a second) stays silent.
  if (!tty_ && (ElapsedSeconds() < 1.0 || last_decile_ >= 10)) return;
  Print(true);
}

}  // namespace vigil
