#pragma once
/// \file
/// Helpers for tests: paths into the source tree, scratch directories and running the real
/// `vigil` executable (tests of commands run the binary a user runs, not a copy of its logic).

#include <string>
#include <vector>

namespace vigil::test {

/// Absolute path of `relative` inside the source tree, e.g. SourcePath("sim/scenarios/x.json");
/// an absolute path (a scenario written into a ScratchDir) is returned as it is.
std::string SourcePath(const std::string& relative);

/// The build tree (absolute), e.g. BinaryDir() + "/services/bin/vigil-world". Its location is
/// compiled into test_support.cc alone, so that the other test files compile the same in any
/// clone (and ccache reuses their objects across clones).
std::string BinaryDir();

/// The built `vigil` executable the tests run.
std::string VigilCli();

/// A fresh directory under the build tree, removed when the object dies.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& tag = "t");
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::string& path() const { return path_; }
  std::string File(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

struct CommandResult {
  int exit_code = -1;
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};

/// Runs `vigil ARGS...` (the built executable) and captures its output.
CommandResult RunVigil(const std::vector<std::string>& args);
/// Runs any command line through /bin/sh.
CommandResult RunShell(const std::string& command_line);

/// Writes `text` to `path` (test fixtures).
void WriteTextFile(const std::string& path, const std::string& text);
std::string ReadTextFile(const std::string& path);

}  // namespace vigil::test
