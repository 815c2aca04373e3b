#pragma once
/// \file
/// `vigil sweep` and its sub-commands, one file each: cmd_sweep.cc (the Monte Carlo of seed
/// §3.3.7 and the dispatch), cmd_sweep_merge.cc (joins shard tables), cmd_sweep_replay.cc (one
/// run alone, by its seed) and cmd_sweep_bench.cc (planner time against search depth). The tables
/// themselves are services/io/sweep_table.h; this header holds what the sub-commands share.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/pursuit/planner.h"
#include "services/io/sweep_table.h"
#include "tools/common/cli.h"

namespace vigil::cmd::sweep {

/// `vigil sweep merge ...`, `vigil sweep replay ...`, `vigil sweep bench ...` (args after the
/// sub-command's name); exit codes as every sub-command (tools/vigil/command.h).
int Merge(const std::vector<std::string>& args);
int Replay(const std::vector<std::string>& args);
int Bench(const std::vector<std::string>& args);

/// "local" -> localSearch (Alg. 3.8), anything else -> mobileAgentsAction (Alg. 3.7); the
/// callers' ArgParser admits only "action" and "local" (AddPlannerOption).
pursuit::PlannerKind ParsePlanner(const std::string& name);

/// Declares `--planner action|local` on `parser`, read into `planner`.
void AddPlannerOption(cli::ArgParser& parser, std::string* planner);

/// Creates `dir` (and its parents); a UsageError when it is empty (`--out DIR` missing).
void EnsureOutDir(const std::string& dir);

/// Sorts `rows` (io::SweepRowLess) and writes DIR/runs.csv, DIR/summary.csv and the capture-index
/// plot (DIR/capture_index.png, or `plot_path`); returns the per-point summary as JSON.
nlohmann::json WriteOutputs(const std::string& dir, std::vector<io::SweepTableRow> rows,
                            const std::string& plot_path);

}  // namespace vigil::cmd::sweep
