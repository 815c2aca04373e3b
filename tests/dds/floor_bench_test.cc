// vigil_bench_dds_floor (tools/bench_dds_floor): the lock-step floor of Fast DDS alone, run as a
// user runs it, on a small set: it must finish, leave no process behind, and print one row per
// way of answering with figures that can be real.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "tests/support/test_support.h"

namespace vigil {
namespace {

TEST(FloorBench, ASmallSetStepsAndPrintsBothRows) {
  const std::string bin = test::BinaryDir() + "/tools/bench_dds_floor/vigil_bench_dds_floor";
  const auto r = test::RunShell(bin + " --processes 3 --steps 300 --domain 186 --profile " +
                                test::SourcePath("deploy/profiles/vigil.xml"));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  int rows = 0;
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("| 3 |", 0) != 0) continue;
    // | 3 | own thread | steps/s | CPU ms/step | switches/step | match s |
    std::vector<std::string> cells;
    std::istringstream row(line);
    for (std::string cell; std::getline(row, cell, '|');) cells.push_back(cell);
    ASSERT_GE(cells.size(), 7u) << line;
    EXPECT_TRUE(cells[2] == " own thread " || cells[2] == " listener ") << line;
    EXPECT_GT(std::stod(cells[3]), 0.0) << line;  // steps/s
    EXPECT_GT(std::stod(cells[4]), 0.0) << line;  // CPU per step
    EXPECT_GE(std::stod(cells[5]), 1.0) << line;  // every step wakes someone
    ++rows;
  }
  EXPECT_EQ(rows, 2) << r.out;
  // Its members exit with it (the bracket keeps pgrep from finding its own shell).
  EXPECT_NE(
      test::RunShell("pgrep -f 'vigil_bench_dds_floo[r] --member .* --domain 186 '").exit_code, 0);
}

}  // namespace
}  // namespace vigil
