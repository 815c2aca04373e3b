// `vigil sweep merge`: joins the runs.csv tables of the shards of one sweep (services/io's sweep
// table reader: a bad cell is an error naming file, line and column) and writes the merged tables
// and plot as one unsharded sweep would.
#include <algorithm>
#include <cstdio>

#include "services/io/input_error.h"
#include "tools/common/cli.h"
#include "tools/common/output.h"
#include "tools/vigil/cmd_sweep.h"

namespace vigil::cmd::sweep {

int Merge(const std::vector<std::string>& args) {
  std::string out_dir, json, plot_path;
  std::vector<std::string> files;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--help" || args[i] == "-h") {
      std::printf(
          "usage: vigil sweep merge --out DIR [--json FILE] [--plot FILE] SHARD.csv...\n"
          "  joins the runs.csv files of the shards of one sweep into DIR/runs.csv, summary.csv\n"
          "  and capture_index.png (or --plot FILE); a run present twice is an error.\n");
      return 0;
    }
    auto value = [&](std::string* out) {
      if (i + 1 >= args.size()) throw cli::UsageError(args[i] + " needs a value");
      *out = args[++i];
    };
    if (args[i] == "--out")
      value(&out_dir);
    else if (args[i] == "--json")
      value(&json);
    else if (args[i] == "--plot")
      value(&plot_path);
    else if (args[i].rfind("--", 0) == 0)
      throw cli::UsageError("unknown option " + args[i]);
    else
      files.push_back(args[i]);
  }
  if (files.empty()) throw cli::UsageError("missing argument SHARD.csv (one or more)");
  std::vector<io::SweepTableRow> rows;
  for (const auto& f : files) {
    auto part = io::ReadSweepTable(f);
    rows.insert(rows.end(), part.begin(), part.end());
  }
  std::sort(rows.begin(), rows.end(), io::SweepRowLess);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (!io::SweepRowLess(rows[i - 1], rows[i])) {
      throw io::InputError(files.front(), "run",
                           "each (depth, beta, gamma, run) once across the shards; run " +
                               std::to_string(rows[i].row.run) + " appears twice");
    }
    if (rows[i].scenario != rows[0].scenario || rows[i].planner != rows[0].planner) {
      throw io::InputError(files.front(), "scenario",
                           "shards of one sweep (same scenario and planner)");
    }
  }
  EnsureOutDir(out_dir);
  auto points = WriteOutputs(out_dir, rows, plot_path);
  std::printf("merged %zu runs from %zu files into %s/runs.csv\n", rows.size(), files.size(),
              out_dir.c_str());
  if (!json.empty())
    out::WriteJson(json, {{"success", true}, {"runs", rows.size()}, {"points", points}});
  return 0;
}

}  // namespace vigil::cmd::sweep
