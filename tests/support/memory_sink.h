#pragma once
/// \file
/// A RecordSink that keeps every sample of an in-process run in memory, for tests.

#include <cstdint>
#include <string>
#include <vector>

#include "sim/in_process_runner.h"

namespace vigil::test {

class MemorySink : public sim::RecordSink {
 public:
  void Write(const sim::Envelope& e) override { samples.push_back(e); }
  void EndStep(std::uint64_t) override {}
  void Finish(std::uint64_t s, const std::string& r) override { steps = s, reason = r; }
  std::vector<sim::Envelope> samples;
  std::uint64_t steps = 0;
  std::string reason;
};

}  // namespace vigil::test
