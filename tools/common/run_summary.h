#pragma once
/// \file
/// The summary of a runtime run, shared by `vigil run`, `vigil launch` and `vigil report`: metrics
/// computed from the recording (so every command reports the same numbers for the same file),
/// printed as a table or written as JSON, and the run's manifest.json.

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "services/io/recording.h"
#include "sim/mission_spec.h"
#include "sim/run_metrics.h"

namespace vigil::runsum {

/// The mission of a recording, rebuilt from the scenario its header holds (variant from the
/// header).
sim::MissionSpec SpecOfRecording(const io::Recording& rec, const std::string& path);
sim::RunMetrics MetricsOfRecording(const io::Recording& rec, const sim::MissionSpec& spec);

struct Timing {
  double wall_seconds = 0.0;  ///< the whole command (a process set: start-up and teardown too)
  std::uint64_t steps = 0;
  double stepping_seconds = 0.0;  ///< wall clock from Clock{0} to the final Clock (0 = unknown)
};

/// Wall-clock seconds between the first and the last Clock of a recording (the lock-step loop
/// alone, without process start-up, discovery and teardown); 0 with fewer than two Clocks.
double SteppingSeconds(const io::Recording& rec);

/// Human-readable summary (missed deadlines, worst slack, idleness per stationary agent, fuel...).
void PrintSummary(std::ostream& os, const sim::MissionSpec& spec, const sim::RunMetrics& m,
                  const io::Recording& rec, const Timing& t);
nlohmann::json SummaryJson(const sim::MissionSpec& spec, const sim::RunMetrics& m,
                           const io::Recording& rec, const Timing& t);

/// Writes DIR/manifest.json: scenario path and hash, seed, variant, revision, transport, the
/// command lines of every process, outcome.
void WriteManifest(const std::string& dir, const std::string& scenario_path,
                   const pb::RecordingHeader& header,
                   const std::vector<std::pair<std::string, std::string>>& processes,
                   const nlohmann::json& outcome);

/// The manifest of a run that could not finish its recording (`error` says why, e.g. a full
/// disk): success false, the error, the process. If even the manifest cannot be written, prints
/// why on stderr instead of throwing (the run's own error is already being reported).
void WriteFailureManifest(const std::string& dir, const std::string& scenario_path,
                          const pb::RecordingHeader& header, const std::string& process,
                          const std::string& error);

/// Creates `dir` (and parents); throws std::runtime_error naming it.
void MakeDirs(const std::string& dir);

}  // namespace vigil::runsum
