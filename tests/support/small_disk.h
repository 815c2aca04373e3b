#pragma once
/// \file
/// A 200 kB tmpfs mounted on a scratch directory for a test's lifetime: where full-disk (ENOSPC)
/// behaviour is tested. Mounting needs root; tests skip with why() when mounted() is false.

#include <string>

#include "tests/support/test_support.h"

namespace vigil::test {

class SmallDisk {
 public:
  explicit SmallDisk(const std::string& size = "200k");
  ~SmallDisk();
  SmallDisk(const SmallDisk&) = delete;
  SmallDisk& operator=(const SmallDisk&) = delete;
  bool mounted() const { return why_.empty(); }
  /// Why the tmpfs could not be mounted (for GTEST_SKIP).
  const std::string& why() const { return why_; }
  std::string File(const std::string& name) const { return dir_.File(name); }

 private:
  ScratchDir dir_;
  std::string why_;
};

/// Files under `dir` whose names say they are temporaries (a write that did not finish).
std::vector<std::string> TemporaryFilesUnder(const std::string& dir);

}  // namespace vigil::test
