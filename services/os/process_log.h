#pragma once
/// \file
/// The log of a vigil process: spdlog to stderr, one line per message with an ISO timestamp
/// (milliseconds, UTC), the level and the process's name, e.g.
///   2026-12-16T10:02:03.456Z info vigil-agent agent/1: joined at step 12
/// `vigil launch` sends each process's stderr to out/logs/NAME.log, so those files read the same
/// across processes and sort by time when merged. Every message is flushed at once: a process may
/// be killed (SIGKILL) at any moment and its last line is what the launcher reports.

#include <optional>
#include <string>

#include <spdlog/spdlog.h>

namespace vigil::proclog {

/// "trace", "debug", "info", "warn", "error" or "off"; nullopt for anything else.
std::optional<spdlog::level::level_enum> ParseLevel(const std::string& text);
/// The accepted names, for usage and error messages.
const char* LevelNames();

/// Makes the default spdlog logger the process's: `program` (e.g. "vigil-agent") and
/// `participant` (e.g. "agent/1", may be empty) name every line.
void SetUp(const std::string& program, const std::string& participant,
           spdlog::level::level_enum level);

}  // namespace vigil::proclog
