#pragma once
/// \file
/// The tables of `vigil sweep` (seed §3.3.7): `runs.csv`, one line per mission of a sweep, which
/// `vigil sweep merge` reads back to join shards, and `summary.csv`, one line per point.
///
/// Numbers are written with ExactNum() (they read back bit for bit, so a merged sweep recomputes
/// its summaries exactly). The reader is strict: the header must be the one the writer writes,
/// every line has its 20 fields, every numeric cell is a whole number of the column's type; the
/// first bad cell throws InputError naming the file, the line, the column and what was expected.

#include <string>
#include <vector>

#include "sim/pursuit/pursuit_sweep.h"

namespace vigil::io {

/// One line of runs.csv: which scenario and planner, the point, the run and its metrics.
/// Per-stationary-agent idleness is stored as its mean and its maximum, so a row read back holds
/// one value in `metrics.idleness_mean` and one in `metrics.idleness_max`.
struct SweepTableRow {
  std::string scenario;
  std::string planner;
  sim::SweepRow row;
};

/// The header line of runs.csv (20 column names, no newline).
const std::string& SweepTableHeader();

/// The shorter of %.15g and %.17g that reads back as exactly `v`: how numbers in tables that are
/// read back are written.
std::string ExactNum(double v);

/// One line of runs.csv (no newline).
std::string FormatSweepRow(const SweepTableRow& row);
/// The whole runs.csv: the header and one line per row, in the given order.
std::string FormatSweepTable(const std::vector<SweepTableRow>& rows);
/// summary.csv: `depth,beta,gamma,runs,mean_capture_index,sd,ci95` and one line per point.
std::string FormatSweepSummary(const std::vector<sim::PointSummary>& points);

/// Parses the text of a runs.csv; `path` names it in errors. Empty lines are skipped, a trailing
/// '\r' is ignored. Throws InputError(path, "line L, column C (NAME)", "expected ...").
std::vector<SweepTableRow> ParseSweepTable(const std::string& text, const std::string& path);
/// Reads and parses a runs.csv file (InputError when it cannot be read, too).
std::vector<SweepTableRow> ReadSweepTable(const std::string& path);

/// The order of runs.csv: by depth, beta, gamma, then run (`vigil sweep merge` finds a run given
/// twice as two neighbours that are not in this order).
bool SweepRowLess(const SweepTableRow& a, const SweepTableRow& b);

}  // namespace vigil::io
