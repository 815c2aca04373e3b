#pragma once
/// \file
/// A small, strict command-line parser for `vigil` sub-commands: positionals and `--flag VALUE`
/// options, typed, with a generated usage text. Unknown flags, missing values and malformed
/// numbers are UsageErrors (exit code 2), never silently ignored.

#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace vigil::cli {

/// Bad command line; `vigil` prints it with the sub-command's usage and exits with code 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// `--help` or `-h` was given: `vigil` prints usage() on stdout and exits with code 0, so no
/// sub-command has to handle help itself.
class HelpRequested : public std::runtime_error {
 public:
  explicit HelpRequested(const std::string& usage) : std::runtime_error(usage) {}
  const char* usage() const { return what(); }
};

class ArgParser {
 public:
  /// `command` is e.g. "vigil visit"; `summary` is one line on what the command does.
  ArgParser(std::string command, std::string summary);

  /// A required (or optional) positional argument, in order.
  void Positional(const std::string& name, const std::string& help, std::string* out,
                  bool required = true);
  /// `--name VALUE` options of several types. `*out` keeps its value when the flag is absent,
  /// and that value is shown as the default in the usage text.
  void Option(const std::string& name, const std::string& help, std::string* out);
  void Option(const std::string& name, const std::string& help, double* out);
  void Option(const std::string& name, const std::string& help, int* out);
  void Option(const std::string& name, const std::string& help, std::uint64_t* out);
  /// A comma-separated list of numbers, e.g. `--depths 1,2,3`.
  void Option(const std::string& name, const std::string& help, std::vector<double>* out);
  void Option(const std::string& name, const std::string& help, std::vector<int>* out);
  /// `--name` alone sets `*out = true`.
  void Switch(const std::string& name, const std::string& help, bool* out);
  /// Restricts a string option to a set of values.
  void Choices(const std::string& name, std::vector<std::string> allowed);

  /// Parses; throws UsageError, or HelpRequested for `--help` / `-h`.
  void Parse(const std::vector<std::string>& args);
  /// True when the option was given on the command line.
  bool Given(const std::string& name) const;

  std::string Usage() const;

 private:
  struct Spec {
    std::string name, help, default_text, type;
    bool is_switch = false;
    bool given = false;
    std::vector<std::string> choices;
    std::function<void(const std::string&)> set;
  };
  struct Pos {
    std::string name, help;
    std::string* out;
    bool required;
  };
  Spec* Find(const std::string& name);
  void Add(Spec spec);

  std::string command_, summary_;
  std::vector<Spec> specs_;
  std::vector<Pos> positionals_;
};

/// Parses a number of the form the options take; throws UsageError mentioning `what`.
double ParseDouble(const std::string& text, const std::string& what);
long long ParseInteger(const std::string& text, const std::string& what);

/// `*value` when the option `--name` was given (then it must be a finite number > 0: otherwise a
/// UsageError naming the option), `fallback` when it was not. For overrides such as
/// `--mission-time`, where a non-positive value is a mistake, never "use the default".
double PositiveOverride(const ArgParser& p, const std::string& name, double value, double fallback);

}  // namespace vigil::cli
