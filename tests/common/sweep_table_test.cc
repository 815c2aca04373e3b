// The sweep table (services/io/sweep_table.h): what `vigil sweep` writes reads back exactly, and a
// bad table is an InputError naming the file, the line, the column and what was expected.
#include "services/io/sweep_table.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "services/io/input_error.h"
#include "tests/support/test_support.h"

namespace vigil {
namespace {

io::SweepTableRow Row(double depth, int run) {
  io::SweepTableRow t;
  t.scenario = "pursuit-A2";
  t.planner = "action";
  t.row.point = {depth, 1.0 / 3.0, 900.0};
  t.row.run = run;
  t.row.seed = 18446744073709551615ull;  // the whole u64 range reads back
  auto& m = t.row.metrics;
  m.intruders = 7;
  m.captured = 4;
  m.lost = 2;
  m.capture_index = 2.0 / 7.0;
  m.missed_deadline_integral = 0.1 + 0.2;  // needs 17 digits
  m.idleness_mean = {1.5};
  m.idleness_max = {3.25};
  m.fuel_used = 12.5;
  m.decisions = 31;
  m.planner_seconds_median = 1e-5;
  m.planner_seconds_p95 = 2.5e-4;
  m.planner_seconds_max = 0.01;
  m.planner_stopped = 1;
  return t;
}

std::string OneRowTable(const std::string& line) {
  return io::SweepTableHeader() + "\n" + line + "\n";
}

/// The error text of parsing `text`, or "" when it parses.
std::string ErrorOf(const std::string& text) {
  try {
    io::ParseSweepTable(text, "runs.csv");
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.file(), "runs.csv");
    return e.what();
  }
  return "";
}

TEST(SweepTable, RoundTripIsExact) {
  const std::vector<io::SweepTableRow> rows = {Row(0.3, 0), Row(0.6, 1), Row(0.1 * 3, 2)};
  const std::string text = io::FormatSweepTable(rows);
  const auto back = io::ParseSweepTable(text, "runs.csv");
  ASSERT_EQ(back.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(back[i].scenario, rows[i].scenario);
    EXPECT_EQ(back[i].row.point.depth, rows[i].row.point.depth);  // bit for bit
    EXPECT_EQ(back[i].row.point.beta, rows[i].row.point.beta);
    EXPECT_EQ(back[i].row.seed, rows[i].row.seed);
    EXPECT_EQ(back[i].row.metrics.missed_deadline_integral,
              rows[i].row.metrics.missed_deadline_integral);
    EXPECT_EQ(back[i].row.metrics.planner_stopped, 1);
  }
  EXPECT_EQ(io::FormatSweepTable(back), text);
}

TEST(SweepTable, IdlenessIsStoredAsMeanAndMax) {
  auto t = Row(0.3, 0);
  t.row.metrics.idleness_mean = {1.0, 2.0, 6.0};
  t.row.metrics.idleness_max = {4.0, 9.0, 2.0};
  const auto back = io::ParseSweepTable(io::FormatSweepTable({t}), "runs.csv");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].row.metrics.idleness_mean, std::vector<double>{3.0});
  EXPECT_EQ(back[0].row.metrics.idleness_max, std::vector<double>{9.0});
}

TEST(SweepTable, AcceptsCrlfAndEmptyLines) {
  std::string text = io::FormatSweepTable({Row(0.3, 0), Row(0.6, 1)});
  std::string crlf;
  for (char c : text) crlf += c == '\n' ? std::string("\r\n\r\n") : std::string(1, c);
  EXPECT_EQ(io::ParseSweepTable(crlf, "runs.csv").size(), 2u);
  EXPECT_TRUE(io::ParseSweepTable(io::SweepTableHeader() + "\n", "runs.csv").empty());
}

TEST(SweepTable, BadHeaderNamesLineOne) {
  EXPECT_NE(ErrorOf("").find("runs.csv: line 1: expected the header"), std::string::npos);
  EXPECT_NE(ErrorOf("depth,beta\n").find("runs.csv: line 1: expected the header"),
            std::string::npos);
}

TEST(SweepTable, WrongFieldCountNamesTheLine) {
  const std::string good = io::FormatSweepRow(Row(0.3, 0));
  const std::string text = io::SweepTableHeader() + "\n" + good + "\n" + good + ",extra\n";
  EXPECT_EQ(ErrorOf(text), "runs.csv: line 3: expected 20 comma-separated fields, got 21");
  // A trailing comma is an empty 21st field, not ignored.
  EXPECT_NE(ErrorOf(OneRowTable(good + ",")).find("got 21"), std::string::npos);
}

TEST(SweepTable, BadCellNamesLineColumnAndExpectation) {
  // The table of one row whose cell `column` (1-based) holds `value`.
  auto cells = [](std::size_t column, const std::string& value) {
    std::string line = io::FormatSweepRow(Row(0.3, 0));
    std::size_t begin = 0;
    for (std::size_t k = 1; k < column; ++k) begin = line.find(',', begin) + 1;
    const std::size_t end = line.find(',', begin);
    line.replace(begin, end == std::string::npos ? std::string::npos : end - begin, value);
    return OneRowTable(line);
  };
  struct Case {
    std::size_t column;
    const char* value;
    const char* error;  // after "runs.csv: line 2, "
  };
  const Case cases[] = {
      {3, "deep", "column 3 (depth): expected a finite number, got 'deep'"},
      {3, "0.3x", "column 3 (depth): expected a finite number, got '0.3x'"},
      {4, "nan", "column 4 (beta): expected a finite number, got 'nan'"},
      {6, "", "column 6 (run): expected an integer, got ''"},
      {7, "-1", "column 7 (seed): expected an unsigned 64-bit integer, got '-1'"},
      {8, "99999999999", "column 8 (intruders): expected an integer, got '99999999999'"},
      {16, " 3", "column 16 (decisions): expected an integer, got ' 3'"},
      {20, "1.5", "column 20 (planner_stopped): expected an integer, got '1.5'"},
  };
  for (const Case& c : cases)
    EXPECT_EQ(ErrorOf(cells(c.column, c.value)), std::string("runs.csv: line 2, ") + c.error);
}

TEST(SweepTable, UnreadableFileIsAnInputError) {
  test::ScratchDir dir("sweep-table");
  EXPECT_THROW(io::ReadSweepTable(dir.File("missing.csv")), io::InputError);
  EXPECT_THROW(io::ReadSweepTable(dir.path()), io::InputError);  // a directory
}

TEST(SweepTable, MergeOfABadShardFailsWithTheCellAndWritesNothing) {
  test::ScratchDir dir("sweep-merge");
  test::WriteTextFile(dir.File("good.csv"), io::FormatSweepTable({Row(0.3, 0)}));
  std::string bad = io::FormatSweepRow(Row(0.3, 1));
  bad.replace(bad.find("pursuit-A2,action,0.3,"), 22, "pursuit-A2,action,x,");
  test::WriteTextFile(dir.File("bad.csv"), OneRowTable(bad));
  const auto r = test::RunVigil(
      {"sweep", "merge", "--out", dir.File("out"), dir.File("good.csv"), dir.File("bad.csv")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("bad.csv: line 2, column 3 (depth): expected a finite number, got 'x'"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("out/runs.csv")));
}

TEST(SweepTable, MergeJoinsShardsInTableOrder) {
  test::ScratchDir dir("sweep-merge-ok");
  test::WriteTextFile(dir.File("a.csv"), io::FormatSweepTable({Row(0.6, 0)}));
  test::WriteTextFile(dir.File("b.csv"), io::FormatSweepTable({Row(0.3, 1), Row(0.3, 0)}));
  const auto r = test::RunVigil({"sweep", "merge", "--out", dir.File("out"), "--plot",
                                 dir.File("out/p.svg"), dir.File("a.csv"), dir.File("b.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(test::ReadTextFile(dir.File("out/runs.csv")),
            io::FormatSweepTable({Row(0.3, 0), Row(0.3, 1), Row(0.6, 0)}));
}

}  // namespace
}  // namespace vigil
