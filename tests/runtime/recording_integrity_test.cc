// .vrec integrity (format 2): every one-byte flip of a small recording is detected or harmless,
// never a silent change; truncations stay torn tails; `record verify` names the first bad record;
// readers refuse a damaged file unless told --salvage; format-1 files (no checksums) still read.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "services/io/input_error.h"
#include "services/io/recording.h"
#include "tests/support/test_support.h"

namespace vigil {
namespace {

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

/// Everything a reader gets out of a recording, as bytes: equal means no record changed.
std::string Content(const io::Recording& r) {
  std::string s = r.header.SerializeAsString();
  for (const auto& x : r.records) s += x.SerializeAsString();
  s += r.has_end ? r.end.SerializeAsString() : std::string("no end");
  return s;
}

/// A small format-2 recording written by `vigil run` (1 simulated time unit: 11 steps).
std::string SmallRecording(const test::ScratchDir& dir) {
  const auto r =
      test::RunVigil({"run", test::SourcePath("sim/scenarios/visitation-team.json"), "--in-process",
                      "--quiet", "--mission-time", "1", "--out", dir.path()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return dir.File("run.vrec");
}

TEST(RecordingIntegrity, EveryOneByteFlipIsDetectedOrHarmless) {
  test::ScratchDir dir("flip");
  const std::string bytes = ReadBytes(SmallRecording(dir));
  const auto original = io::ParseRecording(bytes, "original");
  ASSERT_EQ(original.format, 2u);
  ASSERT_TRUE(original.has_end);
  const std::string want = Content(original);
  std::size_t detected = 0, harmless = 0, silent = 0;
  for (std::size_t at = 0; at < bytes.size(); ++at) {
    std::string flipped = bytes;
    flipped[at] = static_cast<char>(flipped[at] ^ 0xFF);
    try {
      const auto rec = io::ParseRecording(flipped, "flipped");
      if (Content(rec) == want && !rec.torn) {
        ++harmless;
      } else {
        ++silent;
        ADD_FAILURE() << "a flip at byte " << at << " changed the recording without a word"
                      << (rec.torn ? " (reported as a torn tail)" : "");
      }
    } catch (const io::InputError&) {
      ++detected;
    }
  }
  std::cout << "[ byte flips ] " << bytes.size() << " flips: " << detected << " detected, "
            << harmless << " harmless, " << silent << " silent\n";
  EXPECT_EQ(silent, 0u);
}

TEST(RecordingIntegrity, TruncationsAreTornTailsNotDamage) {
  test::ScratchDir dir("cut");
  const std::string bytes = ReadBytes(SmallRecording(dir));
  const auto full = io::ParseRecording(bytes, "full");
  // Magic, then the header's frame: length, its CRC, the payload, the payload's CRC.
  const std::size_t header_end = 8 + 8 + full.header.ByteSizeLong() + 4;
  for (std::size_t cut = 0; cut < bytes.size(); cut += 97) {
    io::Recording rec;
    try {
      rec = io::ParseRecording(bytes.substr(0, cut), "cut");
    } catch (const io::InputError& e) {
      EXPECT_LT(cut, header_end) << "only a cut inside the header is an error: " << e.what();
      continue;
    }
    EXPECT_GE(cut, header_end);
    EXPECT_FALSE(rec.damage.has_value()) << "cut at " << cut;
    // Inside a record: a torn tail; on a record boundary: a file that just ends (no end record).
    EXPECT_TRUE(rec.torn || !rec.has_end) << "cut at " << cut;
    for (std::size_t i = 0; i < rec.records.size(); ++i)
      ASSERT_EQ(rec.records[i].SerializeAsString(), full.records[i].SerializeAsString());
  }
}

TEST(RecordingIntegrity, VerifyNamesTheFirstBadRecordAndReadersNeedSalvage) {
  test::ScratchDir dir("verify");
  const std::string path = SmallRecording(dir);
  auto ok = test::RunVigil({"record", "verify", path});
  EXPECT_EQ(ok.exit_code, 0) << ok.out << ok.err;
  EXPECT_NE(ok.out.find("every checksum matches"), std::string::npos) << ok.out;

  std::string bytes = ReadBytes(path);
  // A byte halfway through the records (the header, with its scenario, is about half the file).
  const std::size_t header_end = 8 + 8 + io::ParseRecording(bytes, path).header.ByteSizeLong() + 4;
  const std::size_t at = header_end + (bytes.size() - header_end) / 2;
  bytes[at] = static_cast<char>(bytes[at] ^ 0x01);
  WriteBytes(path, bytes);
  const auto bad = test::RunVigil({"record", "verify", path});
  EXPECT_EQ(bad.exit_code, 1) << bad.out << bad.err;
  EXPECT_NE(bad.out.find("first bad record"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("at byte"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("after step"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("good records follow"), std::string::npos) << bad.out;

  for (const std::vector<std::string>& cmd :
       {std::vector<std::string>{"record", "info", path},
        {"record", "dump", path},
        {"record", "export", path, "--json", dir.File("x.json")},
        {"record", "diff", path, path},
        {"report", path, "--out", dir.File("rep")}}) {
    const auto r = test::RunVigil(cmd);
    EXPECT_EQ(r.exit_code, 2) << cmd[0] << " " << cmd[1] << ": " << r.out << r.err;
    EXPECT_NE(r.err.find("damaged recording"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--salvage"), std::string::npos) << r.err;
  }
  const auto salvaged = test::RunVigil({"record", "info", path, "--salvage"});
  EXPECT_EQ(salvaged.exit_code, 0) << salvaged.err;
  EXPECT_NE(salvaged.out.find("DAMAGED"), std::string::npos) << salvaged.out;
  const auto report = test::RunVigil({"report", path, "--salvage", "--out", dir.File("rep")});
  EXPECT_EQ(report.exit_code, 0) << report.err;
}

TEST(RecordingIntegrity, FormatOneRecordingsStillRead) {
  // A format-1 file (written before checksums; kept as a fixture, never regenerated).
  const auto rec = io::ReadRecording(test::SourcePath("tests/runtime/data/tiny-v1.vrec"));
  EXPECT_EQ(rec.format, 1u);
  EXPECT_EQ(rec.header.format_version(), 1u);
  EXPECT_GT(rec.records.size(), 10u);
  EXPECT_TRUE(rec.has_end);
  const auto r =
      test::RunVigil({"record", "verify", test::SourcePath("tests/runtime/data/tiny-v1.vrec")});
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("format 1 has no checksums"), std::string::npos) << r.out;
}

TEST(RecordingIntegrity, TheHeadersScenarioIsCheckedAgainstItsSha256) {
  std::string bytes = ReadBytes(test::SourcePath("tests/runtime/data/tiny-v1.vrec"));
  const auto at = bytes.find("\"mission_time\": ");
  ASSERT_NE(at, std::string::npos);
  bytes[at + 12] = 'X';  // "mission_timX": same length, so format 1's framing cannot see it
  try {
    io::ParseRecording(bytes, "flipped.vrec");
    FAIL() << "a changed scenario text was accepted";
  } catch (const io::DamagedRecording& e) {
    EXPECT_NE(std::string(e.what()).find("SHA-256"), std::string::npos) << e.what();
  }
  const auto salvaged = io::ParseRecording(bytes, "flipped.vrec", io::ReadMode::kSalvage);
  EXPECT_FALSE(salvaged.header_sha_ok);
  EXPECT_TRUE(salvaged.damage.has_value());
}

}  // namespace
}  // namespace vigil
