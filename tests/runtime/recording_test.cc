// .vrec recordings: `vigil run` writes one that reads back complete; a cut file reads back its
// prefix and says it is torn; bad scenarios are refused with the field named.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "services/io/input_error.h"
#include "services/io/record_codec.h"
#include "services/io/recording.h"
#include "tests/support/test_support.h"

namespace vigil {
namespace {

TEST(Recording, APursuitBeliefRecordsAndReadsBackWhole) {
  sim::PursuitBelief b;
  b.detection_node = 4, b.detection_time = 2.25, b.paths_time = 2.5, b.origin_node = 4;
  b.origin_time = 2.25, b.path_count = 1234, b.truncated = true;
  b.paths = {{{4, 1, 0}, 0.5}, {{4, 2}, 0.125}};
  b.node_mass = {0.5, 0.125, 0.0, 1.0};
  sim::Envelope e;
  e.step = 50, e.time = 2.5, e.source = "planner", e.seq = 77, e.payload = b;
  const pb::Record r = io::ToRecord(e);
  EXPECT_EQ(r.topic(), 8u);
  EXPECT_TRUE(r.has_pursuit_belief());
  sim::Envelope back;
  ASSERT_TRUE(io::FromRecord(r, &back));
  EXPECT_EQ(back.topic(), sim::Topic::kPursuitBelief);
  EXPECT_EQ(std::get<sim::PursuitBelief>(back.payload), b);
  EXPECT_EQ(back.source, "planner");
}

TEST(Recording, RunWritesACompleteRecordingAndManifest) {
  test::ScratchDir dir("rec");
  const auto r = test::RunVigil({"run", test::SourcePath("sim/scenarios/visitation-team.json"),
                                 "--in-process", "--quiet", "--mission-time", "30", "--out",
                                 dir.path(), "--json", dir.File("s.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("missed deadlines: 0"), std::string::npos) << r.out;
  const auto rec = io::ReadRecording(dir.File("run.vrec"));
  EXPECT_TRUE(rec.has_end);
  EXPECT_FALSE(rec.torn);
  EXPECT_EQ(rec.end.reason(), "completed");
  EXPECT_EQ(rec.header.variant(), "central");
  EXPECT_EQ(rec.header.seed(), 7u);
  EXPECT_GT(rec.header.descriptors().file_size(), 1);
  ASSERT_TRUE(rec.records.front().has_clock() || rec.records.front().source() < "world");
  EXPECT_EQ(rec.records.back().step(), 300u) << "steps 0..300 of a 30-unit mission at dt 0.1";
  const auto manifest = test::ReadTextFile(dir.File("manifest.json"));
  EXPECT_NE(manifest.find(rec.header.scenario_sha256()), std::string::npos);
}

TEST(Recording, ATornTailIsReportedAndThePrefixIsKept) {
  test::ScratchDir dir("torn");
  ASSERT_EQ(test::RunVigil({"run", test::SourcePath("sim/scenarios/visitation-team.json"),
                            "--in-process", "--quiet", "--mission-time", "5", "--out", dir.path()})
                .exit_code,
            0);
  const auto full = io::ReadRecording(dir.File("run.vrec"));
  const auto size = std::filesystem::file_size(dir.File("run.vrec"));
  std::filesystem::resize_file(dir.File("run.vrec"), size / 2 + 3);
  const auto cut = io::ReadRecording(dir.File("run.vrec"));
  EXPECT_TRUE(cut.torn);
  EXPECT_FALSE(cut.has_end);
  EXPECT_GT(cut.records.size(), 10u);
  EXPECT_LT(cut.records.size(), full.records.size());
  for (std::size_t i = 0; i < cut.records.size(); ++i)
    EXPECT_EQ(cut.records[i].SerializeAsString(), full.records[i].SerializeAsString());
}

TEST(Recording, NotARecordingIsAnInputError) {
  test::ScratchDir dir("bad");
  test::WriteTextFile(dir.File("x.vrec"), "hello");
  EXPECT_THROW(io::ReadRecording(dir.File("x.vrec")), io::InputError);
}

TEST(RunCommand, BadScenarioNamesTheFieldAndExitsTwo) {
  test::ScratchDir dir("badsc");
  auto text = test::ReadTextFile(test::SourcePath("sim/scenarios/visitation-team.json"));
  text.replace(text.find("\"step\": 0.1"), 11, "\"step\": -1");
  test::WriteTextFile(dir.File("s.json"), text);
  const auto r = test::RunVigil({"run", dir.File("s.json"), "--in-process", "--out", dir.path()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("runtime.step"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("run.vrec")));
}

}  // namespace
}  // namespace vigil
