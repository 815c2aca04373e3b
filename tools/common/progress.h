#pragma once
/// \file
/// Progress of long work (sweeps, studies, big searches) on stderr: count, rate and ETA.
/// On a terminal it redraws one line; otherwise (CI, pipes) it prints a line every 10 %.
/// Thread-safe: workers call Add() concurrently.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace vigil {

class Progress {
 public:
  /// `total` = 0 means unknown (no percentage or ETA). `quiet` silences it entirely.
  Progress(std::string label, std::uint64_t total, bool quiet = false);
  ~Progress();
  void Add(std::uint64_t n = 1);
  /// Prints the final line (idempotent).
  void Finish();
  std::uint64_t done() const { return done_.load(); }
  double ElapsedSeconds() const;

 private:
  void Print(bool final);
  std::string label_;
  std::uint64_t total_;
  bool quiet_, tty_;
  std::atomic<std::uint64_t> done_{0};
  std::chrono::steady_clock::time_point start_, last_print_;
  int last_decile_ = -1;
  bool finished_ = false;
  std::mutex mu_;
};

}  // namespace vigil
