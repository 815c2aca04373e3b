// `vigil record info|dump|export|diff|verify`: read .vrec recordings (services/io/recording.h).
#include <google/protobuf/util/json_util.h>

#include <filesystem>
#include <iostream>
#include <sstream>

#include "services/io/json_message.h"
#include "services/io/mcap_export.h"
#include "services/io/record_codec.h"
#include "services/io/recording.h"
#include "tools/common/cli.h"
#include "tools/common/output.h"
#include "tools/common/run_summary.h"
#include "tools/vigil/command.h"

namespace vigil::cmd {
namespace {

std::string Json(const google::protobuf::Message& m) {
  std::string s;
  google::protobuf::util::JsonPrintOptions o;
  o.preserve_proto_field_names = true;
  (void)google::protobuf::util::MessageToJsonString(m, &s, o);
  return s;
}

using io::Deterministic;  // a record without its wall-clock stamps (what diff compares)

void PrintTail(const io::Recording& rec) {
  if (rec.damage)
    std::cout << "DAMAGED (read with --salvage): first bad record " << rec.damage->index
              << " at byte " << rec.damage->offset << " (after step " << rec.damage->after_step
              << "): " << rec.damage->what << "; " << rec.damage->bad_records
              << " damaged region(s) skipped, " << rec.damage->good_after
              << " good records after the first\n";
  if (rec.torn)
    std::cout << "torn tail at byte " << rec.torn_at << " of " << rec.bytes
              << ": the records before it are intact (the logger was killed mid-write)\n";
  else if (!rec.has_end)
    std::cout << "no end record: the logger stopped before the run ended\n";
}

int Info(const std::string& path, const std::string& json_path, io::ReadMode mode) {
  const auto rec = io::ReadRecording(path, mode);
  const auto& h = rec.header;
  std::uint64_t last_step = rec.records.empty() ? 0 : rec.records.back().step();
  std::cout << path << ": vigil recording v" << h.format_version() << "\n"
            << "  scenario:   " << h.scenario_name() << " (sha256 "
            << h.scenario_sha256().substr(0, 16) << "...)\n"
            << "  mission:    " << h.mission() << ", variant " << h.variant() << ", seed "
            << h.seed() << "\n"
            << "  transport:  " << h.transport() << ", build " << h.build_revision() << "\n"
            << "  processes:  " << h.participants_size() << "\n"
            << "  records:    " << rec.records.size() << " up to step " << last_step << " ("
            << rec.bytes << " bytes)\n"
            << "  ended:      " << (rec.has_end ? rec.end.reason() : "(no end record)") << "\n";
  PrintTail(rec);
  if (!json_path.empty()) {
    out::WriteJson(json_path, {{"success", !rec.damage},
                               {"damaged", rec.damage.has_value()},
                               {"records", rec.records.size()},
                               {"last_step", last_step},
                               {"ended", rec.has_end ? rec.end.reason() : ""},
                               {"torn", rec.torn},
                               {"variant", h.variant()},
                               {"transport", h.transport()},
                               {"seed", h.seed()}});
  }
  return 0;
}

int Dump(const std::string& path, io::ReadMode mode) {
  const auto rec = io::ReadRecording(path, mode);
  std::cout << Json(rec.header.has_descriptors() ? [&] {
    auto h = rec.header;
    h.clear_descriptors();
    return h;
  }() : rec.header) << "\n";
  for (const auto& r : rec.records) std::cout << Json(r) << "\n";
  PrintTail(rec);
  return 0;
}

std::string CsvField(const std::string& s) {
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

int Export(const std::string& path, const std::string& csv, const std::string& json,
           const std::string& mcap, io::ReadMode mode) {
  if (csv.empty() && json.empty() && mcap.empty())
    throw cli::UsageError("export needs --csv FILE, --json FILE or --mcap FILE");
  for (const auto* out : {&csv, &json, &mcap}) {
    std::error_code ec;
    if (!out->empty() && std::filesystem::equivalent(path, *out, ec))
      throw cli::UsageError("export would overwrite the recording " + path + " with " + *out);
  }
  const auto rec = io::ReadRecording(path, mode);
  if (!mcap.empty()) {
    io::McapExportSummary m;
    io::WriteFileAtomic(mcap, io::RecordingToMcap(rec, path, &m));
    std::cout << mcap << ": " << m.channels << " channels, " << m.schemas << " schemas, "
              << m.messages << " messages (" << m.records << " records";
    if (m.skipped > 0) std::cout << ", " << m.skipped << " without a known payload skipped";
    std::cout << ")\n";
  }
  if (!csv.empty()) {
    std::ostringstream s;
    s << "step,time,source,seq,wall_ns,topic,payload\n";
    for (const auto& r : rec.records) {
      auto p = r;
      p.clear_step(), p.clear_time(), p.clear_source(), p.clear_seq(), p.clear_wall_ns(),
          p.clear_topic();
      s << r.step() << "," << r.time() << "," << r.source() << "," << r.seq() << "," << r.wall_ns()
        << "," << r.topic() << "," << CsvField(Json(p)) << "\n";
    }
    out::WriteText(csv, s.str());
  }
  if (!json.empty()) {
    nlohmann::json j;
    j["success"] = !rec.damage;
    j["damaged"] = rec.damage.has_value();
    j["torn"] = rec.torn;
    j["ended"] = rec.has_end ? rec.end.reason() : "";
    auto h = rec.header;
    h.clear_descriptors();
    j["header"] = nlohmann::json::parse(Json(h));
    j["records"] = nlohmann::json::array();
    for (const auto& r : rec.records) j["records"].push_back(nlohmann::json::parse(Json(r)));
    out::WriteJson(json, j);
  }
  return 0;
}

int Diff(const std::string& a, const std::string& b, io::ReadMode mode) {
  const auto x = io::ReadRecording(a, mode), y = io::ReadRecording(b, mode);
  const std::size_t n = std::min(x.records.size(), y.records.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (Deterministic(x.records[i]).SerializeAsString() ==
        Deterministic(y.records[i]).SerializeAsString())
      continue;
    std::cout << "records differ at #" << i << " (step " << x.records[i].step() << "):\n  " << a
              << ": " << Json(Deterministic(x.records[i])) << "\n  " << b << ": "
              << Json(Deterministic(y.records[i])) << "\n";
    return 1;
  }
  if (x.records.size() != y.records.size()) {
    std::cout << "same first " << n << " records; " << a << " has " << x.records.size() << ", " << b
              << " has " << y.records.size() << "\n";
    return 1;
  }
  std::cout << "equal: " << n << " records (wall-clock stamps ignored; " << x.header.transport()
            << " vs " << y.header.transport() << ")\n";
  return 0;
}

/// Checks every checksum and the header's SHA-256: exit 0 when intact (a torn tail is allowed:
/// it is how a killed logger leaves a file), 1 when damaged, naming the first bad record.
int Verify(const std::string& path) {
  io::Recording rec;
  try {
    rec = io::ReadRecording(path, io::ReadMode::kSalvage);
  } catch (const io::DamagedRecording& e) {  // the header itself: nothing to salvage
    std::cout << path << ": DAMAGED: first bad record: the header at byte " << e.damage().offset
              << ": " << e.damage().what << "\n";
    return 1;
  }
  std::uint64_t last_step = rec.records.empty() ? 0 : rec.records.back().step();
  if (rec.damage) {
    const auto& d = *rec.damage;
    std::cout << path << ": DAMAGED: first bad record " << d.index << " at byte " << d.offset
              << " (after step " << d.after_step << "): " << d.what << "\n  " << d.good_after
              << " good records follow it; " << d.bad_records << " damaged region(s) in all; "
              << rec.records.size() << " records check (`--salvage` reads them)\n";
    return 1;
  }
  std::cout << path << ": ok: format " << rec.format << ", " << rec.records.size()
            << " records up to step " << last_step
            << (rec.format >= 2
                    ? ", every checksum matches"
                    : " (format 1 has no checksums: framing and header SHA-256 checked)")
            << ", header SHA-256 matches\n";
  PrintTail(rec);
  return 0;
}

int Record(const std::vector<std::string>& args) {
  cli::ArgParser p(
      "vigil record",
      "inspect a .vrec recording: info | dump | export --csv F --json F --mcap F | diff A B | "
      "verify");
  std::string action, file, other, csv, json, mcap;
  bool salvage = false;
  p.Positional("ACTION", "info, dump, export, diff or verify", &action);
  p.Positional("RUN.vrec", "recording", &file);
  p.Positional("OTHER.vrec", "second recording (diff)", &other, false);
  p.Option("csv", "export: write CSV here", &csv);
  p.Option("json", "info: summary JSON; export: every record as JSON", &json);
  p.Option("mcap", "export: an MCAP file for Foxglove (Protobuf channels per topic, 3D scene, log)",
           &mcap);
  p.Switch("salvage",
           "read a damaged recording anyway: skip the records whose checksums fail (and say so)",
           &salvage);
  p.Parse(args);
  const io::ReadMode mode = salvage ? io::ReadMode::kSalvage : io::ReadMode::kStrict;
  if (action == "info") return Info(file, json, mode);
  if (action == "dump") return Dump(file, mode);
  if (action == "export") return Export(file, csv, json, mcap, mode);
  if (action == "verify") return Verify(file);
  if (action == "diff") {
    if (other.empty()) throw cli::UsageError("diff needs two recordings");
    return Diff(file, other, mode);
  }
  throw cli::UsageError("unknown action '" + action +
                        "': expected info, dump, export, diff or verify");
}

}  // namespace
VIGIL_COMMAND("record", "inspect, export or compare .vrec recordings", &Record);
}  // namespace vigil::cmd
