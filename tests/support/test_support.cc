#include "tests/support/test_support.h"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace vigil::test {

std::string SourcePath(const std::string& relative) {
  if (!relative.empty() && relative.front() == '/') return relative;  // already absolute
  return std::string(VIGIL_SOURCE_DIR) + "/" + relative;
}

std::string BinaryDir() { return VIGIL_BINARY_DIR; }

std::string VigilCli() { return VIGIL_CLI; }

ScratchDir::ScratchDir(const std::string& tag) {
  static std::atomic<int> counter{0};
  path_ = std::string(VIGIL_BINARY_DIR) + "/test-scratch/" + tag + "-" +
          std::to_string(::getpid()) + "-" + std::to_string(counter++);
  std::filesystem::remove_all(path_);
  std::filesystem::create_directories(path_);
}

ScratchDir::~ScratchDir() {
  // A failed test keeps its files (logs, recordings) for whoever reads the failure.
  if (::testing::Test::HasFailure()) {
    std::cerr << "kept for the failed test: " << path_ << "\n";
    return;
  }
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

namespace {
std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'')
      out += "'\\''";
    else
      out += c;
  }
  return out + "'";
}
}  // namespace

CommandResult RunShell(const std::string& command_line) {
  ScratchDir dir("cmd");
  const std::string out_path = dir.File("stdout"), err_path = dir.File("stderr");
  const std::string full =
      "(" + command_line + ") >" + Quote(out_path) + " 2>" + Quote(err_path) + " </dev/null";
  CommandResult r;
  const int status = std::system(full.c_str());
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = ReadTextFile(out_path);
  r.err = ReadTextFile(err_path);
  return r;
}

CommandResult RunVigil(const std::vector<std::string>& args) {
  std::string line = Quote(VIGIL_CLI);
  for (const auto& a : args) line += " " + Quote(a);
  return RunShell(line);
}

void WriteTextFile(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot write " + path);
  f << text;
}

std::string ReadTextFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace vigil::test
