// `vigil run SCENARIO --in-process`: the runtime's components in one process, lock-step, wired by
// the in-memory bus; writes DIR/run.vrec and DIR/manifest.json and prints the summary.
#include <iostream>

#include "services/convert/runtime_convert.h"
#include "services/io/input_error.h"
#include "services/io/recording.h"
#include "services/os/scoped_interrupt.h"
#include "sim/in_process_runner.h"
#include "sim/lockstep.h"
#include "sim/process_plan.h"
#include "tools/common/cli.h"
#include "tools/common/output.h"
#include "tools/common/progress.h"
#include "tools/common/run_summary.h"
#include "tools/vigil/command.h"

namespace vigil::cmd {
namespace {

int RunCommand(const std::vector<std::string>& args) {
  cli::ArgParser p("vigil run", "fly a runtime mission in one process (lock-step, in-memory bus)");
  std::string scenario, variant, out_dir = "out/run", json_path, faults;
  bool in_process = false, quiet = false;
  double mission_time = 0;
  p.Positional("SCENARIO", "scenario file (JSON)", &scenario);
  p.Switch("in-process",
           "run every component in this process (the only mode of `run`; see `vigil launch`)",
           &in_process);
  p.Option("variant", "central | decentralized (default: the scenario's)", &variant);
  p.Choices("variant", {"central", "decentralized"});
  p.Option("out", "output directory (run.vrec, manifest.json)", &out_dir);
  p.Option("mission-time", "override runtime.mission_time", &mission_time);
  p.Option("json", "write the summary as JSON", &json_path);
  p.Option("fault",
           "faults added to runtime.faults, comma-separated STEP:PARTICIPANT:KIND[:SECONDS] "
           "(applied as the scheduler's events; a pause changes nothing in one process)",
           &faults);
  p.Switch("quiet", "no progress", &quiet);
  p.Parse(args);
  if (!in_process)
    throw cli::UsageError("vigil run needs --in-process (a DDS process set is `vigil launch`)");
  std::string json_text;
  sim::MissionSpec spec = convert::LoadMissionSpec(scenario, &json_text);
  if (!variant.empty()) sim::ParseVariant(variant, &spec.runtime.variant);
  spec.runtime.mission_time =
      cli::PositiveOverride(p, "mission-time", mission_time, spec.runtime.mission_time);
  std::string why;
  if (!sim::AddFaults(faults, &spec, &why)) throw cli::UsageError("--fault: " + why);
  if (auto e = spec.Validate()) throw io::InputError("--mission-time/--fault", *e);
  runsum::MakeDirs(out_dir);
  std::vector<std::string> names;
  for (const auto& proc : sim::PlanProcesses(spec)) names.push_back(proc.name);
  const auto header =
      io::MakeRecordingHeader(spec, json_text, "in-process", names, out::BuildRevision());
  const std::string vrec = out_dir + "/run.vrec";
  sim::RunOutcome outcome;
  std::string write_error;  // a full disk or I/O error while recording: reported, not a crash
  {
    io::RecordingWriter writer(vrec, header);
    // Ctrl-C ends the run at the next step and the recording is closed with "interrupted".
    const ScopedInterrupt interrupt(ScopedInterrupt::Second::kIgnored);
    Progress progress("run", spec.Steps() + 1, quiet);
    try {
      outcome = sim::RunInProcess(spec, &writer, ScopedInterrupt::flag(),
                                  [&](std::uint64_t) { progress.Add(); });
    } catch (const io::RecordingWriteError& e) {
      write_error = e.what();
      outcome.end_reason = "recording failed";
    }
    progress.Finish();
  }
  if (!write_error.empty()) {
    std::cerr << "vigil run: error: " << write_error << "\n";
    runsum::WriteFailureManifest(out_dir, scenario, header, "vigil run (in-process)", write_error);
    return 1;
  }
  const io::Recording rec = io::ReadRecording(vrec);
  const auto metrics = runsum::MetricsOfRecording(rec, spec);
  const runsum::Timing timing{outcome.wall_seconds, outcome.steps};
  runsum::PrintSummary(std::cout, spec, metrics, rec, timing);
  auto summary = runsum::SummaryJson(spec, metrics, rec, timing);
  summary["success"] = outcome.end_reason == "completed" && metrics.missed_deadlines == 0;
  summary["processes_lost"] = outcome.losses;
  summary["faults"] = spec.runtime.faults.size();
  if (!outcome.losses.empty())
    std::cout << "participants lost and tolerated: " << outcome.losses.size() << "\n";
  for (const auto& l : outcome.losses) std::cout << "  " << l << "\n";
  std::string cmdline = "vigil run";
  for (const auto& a : args) cmdline += " " + a;
  runsum::WriteManifest(out_dir, scenario, header, {{"vigil run (in-process)", cmdline}}, summary);
  if (!json_path.empty()) out::WriteJson(json_path, summary);
  std::cout << "recording: " << vrec << "\n";
  if (outcome.end_reason == "interrupted") return kInterruptedExit;
  return outcome.end_reason == "completed" ? 0 : 1;
}

}  // namespace
VIGIL_COMMAND("run", "fly a runtime mission in one process, write a recording", &RunCommand);
}  // namespace vigil::cmd
