// Full disks: on a 200 kB tmpfs every writer fails with a message naming its file and exit 1,
// the recording stays readable to its last complete step, the manifest is written or the reason
// it is not is printed, and nothing half-written is left under a final name. Needs root to
// mount the tmpfs; skips with a message otherwise.
#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

#include "services/io/json_message.h"
#include "services/io/recording.h"
#include "tests/support/small_disk.h"
#include "tests/support/test_support.h"

namespace vigil {
namespace {

using test::SmallDisk;

TEST(DiskFull, RunInProcessReportsTheFileAndKeepsARecordingOfWholeSteps) {
  SmallDisk disk;
  if (!disk.mounted()) GTEST_SKIP() << disk.why();
  const auto r = test::RunVigil({"run", test::SourcePath("sim/scenarios/visitation-team.json"),
                                 "--in-process", "--quiet", "--out", disk.File("out")});
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("run.vrec"), std::string::npos) << r.err;
  // Readable (strict: no damage) to its last complete step; no torn record.
  const auto rec = io::ReadRecording(disk.File("out/run.vrec"));
  EXPECT_FALSE(rec.torn);
  EXPECT_FALSE(rec.has_end);
  ASSERT_FALSE(rec.records.empty());
  const auto last = rec.records.back().step();
  std::size_t in_last = 0;
  for (const auto& x : rec.records) in_last += x.step() == last;
  EXPECT_GT(in_last, 1u) << "the last step is whole, not one stray record";
  const bool manifest = std::filesystem::exists(disk.File("out/manifest.json"));
  EXPECT_TRUE(manifest || r.err.find("manifest.json not written") != std::string::npos) << r.err;
  EXPECT_TRUE(test::TemporaryFilesUnder(disk.File("out")).empty());
}

TEST(DiskFull, AtomicWritesFailNamingTheFileAndLeaveNothing) {
  SmallDisk disk;
  if (!disk.mounted()) GTEST_SKIP() << disk.why();
  const std::string big(400 * 1024, 'x');
  try {
    io::WriteFileAtomic(disk.File("big.json"), big);
    FAIL() << "400 kB fitted on a 200 kB disk";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("big.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(disk.File("big.json")));
  EXPECT_TRUE(test::TemporaryFilesUnder(disk.File("")).empty());
}

TEST(DiskFull, RecordOutputsOnAFullDiskExitOne) {
  SmallDisk disk;
  if (!disk.mounted()) GTEST_SKIP() << disk.why();
  // Export of a recording whose JSON does not fit.
  test::ScratchDir elsewhere("enospc-src");
  ASSERT_EQ(
      test::RunVigil({"run", test::SourcePath("sim/scenarios/visitation-team.json"), "--in-process",
                      "--quiet", "--mission-time", "20", "--out", elsewhere.path()})
          .exit_code,
      0);
  const auto r = test::RunVigil(
      {"record", "export", elsewhere.File("run.vrec"), "--json", disk.File("all.json")});
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("all.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(disk.File("all.json")));
  EXPECT_TRUE(test::TemporaryFilesUnder(disk.File("")).empty());
}

}  // namespace
}  // namespace vigil
