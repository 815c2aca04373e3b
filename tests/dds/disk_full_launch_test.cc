// vigil launch on a full disk (a 200 kB tmpfs): the logger exits with an error instead of
// aborting, the launcher names it and says the disk is full, the recording reads to its last
// complete step, and the manifest's failure is reported. Needs root to mount the tmpfs.
#include <gtest/gtest.h>

#include <filesystem>

#include "services/io/recording.h"
#include "tests/support/small_disk.h"
#include "tests/support/test_support.h"

namespace vigil {
namespace {

TEST(DiskFullLaunch, TheLoggerFailsCleanlyAndTheLauncherSaysWhy) {
  test::SmallDisk disk;
  if (!disk.mounted()) GTEST_SKIP() << disk.why();
  const auto r = test::RunVigil({"launch", test::SourcePath("sim/scenarios/visitation-team.json"),
                                 "--domain", "141", "--out", disk.File("out"), "--profile",
                                 test::SourcePath("deploy/profiles/vigil.xml"), "--insecure"});
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("process logger failed (exit code 1)"), std::string::npos)
      << "the logger must exit, not abort: " << r.err;
  EXPECT_NE(r.err.find("is full"), std::string::npos) << r.err;
  const auto rec = io::ReadRecording(disk.File("out/run.vrec"));
  EXPECT_FALSE(rec.torn);
  EXPECT_FALSE(rec.records.empty());
  EXPECT_TRUE(std::filesystem::exists(disk.File("out/manifest.json")) ||
              r.err.find("manifest.json: write failed") != std::string::npos)
      << r.err;
  EXPECT_TRUE(test::TemporaryFilesUnder(disk.File("out")).empty());
}

}  // namespace
}  // namespace vigil
