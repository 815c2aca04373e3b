#include "services/io/sweep_table.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <system_error>

#include "services/io/input_error.h"
#include "services/io/json_message.h"

namespace vigil::io {

namespace {

constexpr std::size_t kColumns = 20;

const std::vector<std::string>& ColumnNames() {
  static const auto* names = [] {
    auto* v = new std::vector<std::string>{"scenario",
                                           "planner",
                                           "depth",
                                           "beta",
                                           "gamma",
                                           "run",
                                           "seed",
                                           "intruders",
                                           "captured",
                                           "lost",
                                           "capture_index",
                                           "missed_deadline_integral",
                                           "idleness_mean",
                                           "idleness_max",
                                           "fuel_used",
                                           "decisions",
                                           "planner_median_s",
                                           "planner_p95_s",
                                           "planner_max_s",
                                           "planner_stopped"};
    return v;
  }();
  return *names;
}

/// Splits on ',' keeping empty fields ("a,,b" has three; "a," has two).
std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> fields(1);
  for (char c : line) {
    if (c == ',')
      fields.emplace_back();
    else
      fields.back().push_back(c);
  }
  return fields;
}

/// The cells of one line, read as the types of their columns; the first bad cell throws.
class LineCells {
 public:
  LineCells(const std::string& path, int line, std::vector<std::string> cells)
      : path_(path), line_(line), cells_(std::move(cells)) {}

  const std::string& Text(std::size_t i) const { return cells_[i]; }

  double Real(std::size_t i) const {
    double v = 0;  // every metric is finite; a NaN point would also break the merge's sort
    if (!Whole(i, &v) || !std::isfinite(v)) Fail(i, "a finite number");
    return v;
  }
  int Int(std::size_t i) const {
    int v = 0;
    if (!Whole(i, &v)) Fail(i, "an integer");
    return v;
  }
  std::uint64_t U64(std::size_t i) const {
    std::uint64_t v = 0;
    if (!Whole(i, &v)) Fail(i, "an unsigned 64-bit integer");
    return v;
  }

 private:
  /// Parses the whole cell as T (std::from_chars: no leading '+' or white space, no trailing
  /// characters, no overflow).
  template <typename T>
  bool Whole(std::size_t i, T* v) const {
    const std::string& c = cells_[i];
    if (c.empty()) return false;
    const auto r = std::from_chars(c.data(), c.data() + c.size(), *v);
    return r.ec == std::errc() && r.ptr == c.data() + c.size();
  }
  [[noreturn]] void Fail(std::size_t i, const std::string& expected) const {
    throw InputError(path_,
                     "line " + std::to_string(line_) + ", column " + std::to_string(i + 1) + " (" +
                         ColumnNames()[i] + ")",
                     "expected " + expected + ", got '" + cells_[i] + "'");
  }
  const std::string& path_;
  int line_;
  std::vector<std::string> cells_;
};

SweepTableRow ParseLine(const LineCells& c) {
  SweepTableRow t;
  t.scenario = c.Text(0);
  t.planner = c.Text(1);
  t.row.point = {c.Real(2), c.Real(3), c.Real(4)};
  t.row.run = c.Int(5);
  t.row.seed = c.U64(6);
  auto& m = t.row.metrics;
  m.intruders = c.Int(7);
  m.captured = c.Int(8);
  m.lost = c.Int(9);
  m.capture_index = c.Real(10);
  m.missed_deadline_integral = c.Real(11);
  m.idleness_mean = {c.Real(12)};
  m.idleness_max = {c.Real(13)};
  m.fuel_used = c.Real(14);
  m.decisions = c.Int(15);
  m.planner_seconds_median = c.Real(16);
  m.planner_seconds_p95 = c.Real(17);
  m.planner_seconds_max = c.Real(18);
  m.planner_stopped = c.Int(19);
  return t;
}

}  // namespace

const std::string& SweepTableHeader() {
  static const std::string header = [] {
    std::string h;
    for (const auto& n : ColumnNames()) h += (h.empty() ? "" : ",") + n;
    return h;
  }();
  return header;
}

std::string ExactNum(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  if (std::strtod(buf, nullptr) != v) std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string FormatSweepRow(const SweepTableRow& t) {
  const auto& m = t.row.metrics;
  double idle_mean = 0, idle_max = 0;
  for (double v : m.idleness_mean) idle_mean += v / static_cast<double>(m.idleness_mean.size());
  for (double v : m.idleness_max) idle_max = std::max(idle_max, v);
  std::ostringstream s;
  s << t.scenario << ',' << t.planner << ',' << ExactNum(t.row.point.depth) << ','
    << ExactNum(t.row.point.beta) << ',' << ExactNum(t.row.point.gamma) << ',' << t.row.run << ','
    << t.row.seed << ',' << m.intruders << ',' << m.captured << ',' << m.lost << ','
    << ExactNum(m.capture_index) << ',' << ExactNum(m.missed_deadline_integral) << ','
    << ExactNum(idle_mean) << ',' << ExactNum(idle_max) << ',' << ExactNum(m.fuel_used) << ','
    << m.decisions << ',' << ExactNum(m.planner_seconds_median) << ','
    << ExactNum(m.planner_seconds_p95) << ',' << ExactNum(m.planner_seconds_max) << ','
    << m.planner_stopped;
  return s.str();
}

std::string FormatSweepTable(const std::vector<SweepTableRow>& rows) {
  std::string csv = SweepTableHeader() + "\n";
  for (const auto& r : rows) csv += FormatSweepRow(r) + "\n";
  return csv;
}

std::string FormatSweepSummary(const std::vector<sim::PointSummary>& points) {
  std::string s = "depth,beta,gamma,runs,mean_capture_index,sd,ci95\n";
  for (const auto& p : points)
    s += ExactNum(p.point.depth) + "," + ExactNum(p.point.beta) + "," + ExactNum(p.point.gamma) +
         "," + std::to_string(p.runs) + "," + ExactNum(p.mean) + "," + ExactNum(p.sd) + "," +
         ExactNum(p.ci95) + "\n";
  return s;
}

std::vector<SweepTableRow> ParseSweepTable(const std::string& text, const std::string& path) {
  std::istringstream in(text);
  std::string line;
  auto chomp = [&line] {
    if (!line.empty() && line.back() == '\r') line.pop_back();
  };
  if (!std::getline(in, line))
    throw InputError(path, "line 1",
                     "expected the header of `vigil sweep` runs.csv, got an empty file");
  chomp();
  if (line != SweepTableHeader())
    throw InputError(path, "line 1",
                     "expected the header of `vigil sweep` runs.csv (" + SweepTableHeader() + ")");
  std::vector<SweepTableRow> rows;
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    chomp();
    if (line.empty()) continue;
    auto fields = SplitFields(line);
    if (fields.size() != kColumns)
      throw InputError(path, "line " + std::to_string(number),
                       "expected " + std::to_string(kColumns) + " comma-separated fields, got " +
                           std::to_string(fields.size()));
    rows.push_back(ParseLine(LineCells(path, number, std::move(fields))));
  }
  return rows;
}

std::vector<SweepTableRow> ReadSweepTable(const std::string& path) {
  return ParseSweepTable(ReadFile(path), path);
}

bool SweepRowLess(const SweepTableRow& a, const SweepTableRow& b) {
  const auto& x = a.row.point;
  const auto& y = b.row.point;
  if (x.depth != y.depth) return x.depth < y.depth;
  if (x.beta != y.beta) return x.beta < y.beta;
  if (x.gamma != y.gamma) return x.gamma < y.gamma;
  return a.row.run < b.row.run;
}

}  // namespace vigil::io
