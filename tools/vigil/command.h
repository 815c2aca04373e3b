#pragma once
/// \file
/// Sub-commands of `vigil` register themselves: each tools/vigil/cmd_*.cc defines a function
/// `int Run(const std::vector<std::string>& args)` and a VIGIL_COMMAND line. The executable links
/// every cmd_*.cc directly, so registration cannot be dropped by the linker.
///
/// Exit codes shared by all sub-commands: 0 = the command did its job (whatever the mission's
/// outcome; see `success` in --json), 1 = a runtime failure, 2 = bad command line or bad input
/// (file, field, what was expected), 130 = interrupted.

#include <functional>
#include <string>
#include <vector>

namespace vigil::cmd {

using Handler = std::function<int(const std::vector<std::string>& args)>;

struct Command {
  std::string name;     ///< e.g. "visit"
  std::string summary;  ///< one line for `vigil help`
  Handler run;
};

/// All registered commands, sorted by name.
std::vector<Command>& Registry();

struct Registrar {
  Registrar(std::string name, std::string summary, Handler run);
};

}  // namespace vigil::cmd

#define VIGIL_CONCAT_INNER(a, b) a##b
#define VIGIL_CONCAT(a, b) VIGIL_CONCAT_INNER(a, b)
/// Registers a sub-command: VIGIL_COMMAND("visit", "one line", &RunVisit);
#define VIGIL_COMMAND(name, summary, fn) \
  static const ::vigil::cmd::Registrar VIGIL_CONCAT(vigil_registrar_, __LINE__)(name, summary, fn)
