// The `vigil` command: dispatches to the registered sub-commands (see command.h).
#include <algorithm>
#include <cstdio>
#include <exception>
#include <iostream>

#include "services/io/input_error.h"
#include "tools/common/cli.h"
#include "tools/common/output.h"
#include "tools/vigil/command.h"

namespace vigil::cmd {

std::vector<Command>& Registry() {
  static std::vector<Command> commands;
  return commands;
}

Registrar::Registrar(std::string name, std::string summary, Handler run) {
  auto& r = Registry();
  r.push_back({std::move(name), std::move(summary), std::move(run)});
  std::sort(r.begin(), r.end(), [](const Command& a, const Command& b) { return a.name < b.name; });
}

namespace {

void PrintHelp() {
  std::printf("usage: vigil COMMAND [args] (vigil COMMAND --help for its options)\n\ncommands:\n");
  for (const auto& c : Registry()) std::printf("  %-10s %s\n", c.name.c_str(), c.summary.c_str());
}

int Version(const std::vector<std::string>&) {
  std::printf("vigil %s\n", out::BuildRevision());
  return 0;
}

VIGIL_COMMAND("version", "print the build revision", &Version);

}  // namespace
}  // namespace vigil::cmd

int main(int argc, char** argv) {
  using namespace vigil;
  if (argc < 2 || std::string(argv[1]) == "help" || std::string(argv[1]) == "--help" ||
      std::string(argv[1]) == "-h") {
    cmd::PrintHelp();
    return argc < 2 ? 2 : 0;
  }
  const std::string name = argv[1];
  const std::vector<std::string> args(argv + 2, argv + argc);
  for (const auto& c : cmd::Registry()) {
    if (c.name != name) continue;
    try {
      return c.run(args);
    } catch (const cli::HelpRequested& h) {
      std::cout << h.usage();
      return 0;
    } catch (const cli::UsageError& e) {
      std::cerr << "vigil " << name << ": " << e.what() << "\n(see: vigil " << name << " --help)\n";
      return 2;
    } catch (const io::InputError& e) {
      std::cerr << "vigil " << name << ": error: " << e.what() << "\n";
      return 2;
    } catch (const std::exception& e) {
      std::cerr << "vigil " << name << ": error: " << e.what() << "\n";
      return 1;
    }
  }
  std::cerr << "vigil: unknown command '" << name << "'\n";
  cmd::PrintHelp();
  return 2;
}
