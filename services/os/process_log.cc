#include "services/os/process_log.h"

#include <spdlog/pattern_formatter.h>
#include <spdlog/sinks/stdout_sinks.h>

namespace vigil::proclog {

std::optional<spdlog::level::level_enum> ParseLevel(const std::string& text) {
  for (const auto level : {spdlog::level::trace, spdlog::level::debug, spdlog::level::info,
                           spdlog::level::warn, spdlog::level::err, spdlog::level::off}) {
    const auto name = spdlog::level::to_string_view(level);
    if (text == std::string(name.data(), name.size()) ||
        (level == spdlog::level::err && text == "error"))
      return level;
  }
  return std::nullopt;
}

const char* LevelNames() { return "trace, debug, info, warn, error or off"; }

void SetUp(const std::string& program, const std::string& participant,
           spdlog::level::level_enum level) {
  auto sink = std::make_shared<spdlog::sinks::stderr_sink_mt>();
  auto logger = std::make_shared<spdlog::logger>(program, sink);
  const std::string who = participant.empty() ? program : program + " " + participant;
  // UTC timestamps so that logs of processes on several hosts merge by time.
  logger->set_formatter(std::make_unique<spdlog::pattern_formatter>(
      "%Y-%m-%dT%H:%M:%S.%eZ %l " + who + ": %v", spdlog::pattern_time_type::utc));
  logger->set_level(level);
  logger->flush_on(spdlog::level::trace);
  spdlog::set_default_logger(std::move(logger));
}

}  // namespace vigil::proclog
