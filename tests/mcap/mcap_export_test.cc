// `vigil record export --mcap`: the file of a real run read back by @mcap/core (MCAP's own
// TypeScript reader, run by Node: tests/mcap/check_mcap.mjs, installed by deploy/setup.sh) and
// compared with the recording and `vigil record dump`; bad input leaves no file.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "services/io/input_error.h"
#include "services/io/mcap_export.h"
#include "services/io/recording.h"
#include "sim/msg/clock.h"
#include "tests/support/test_support.h"

namespace vigil {
namespace {

/// Why the Node check cannot run here ("" when it can).
std::string NodeMissing() {
  if (test::RunShell("command -v node").exit_code != 0) return "node is not installed";
  if (!std::filesystem::exists(test::SourcePath("tests/mcap/node_modules/@mcap/core/package.json")))
    return "tests/mcap/node_modules is not installed: run deploy/setup.sh (npm ci in tests/mcap)";
  return "";
}

/// `vigil run` of visitation-team for `mission_time` into `dir` (its run.vrec).
void RunVisitationTeam(const test::ScratchDir& dir, const std::string& mission_time) {
  const auto run =
      test::RunVigil({"run", test::SourcePath("sim/scenarios/visitation-team.json"), "--in-process",
                      "--quiet", "--mission-time", mission_time, "--out", dir.path()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
}

TEST(McapExport, McapCoreReadsTheExportOfARunAsTheRecordingAndDumpSayIt) {
  const std::string missing = NodeMissing();
  if (!missing.empty()) GTEST_SKIP() << "SKIPPED, no third-party MCAP reader: " << missing;
  test::ScratchDir dir("mcap");
  RunVisitationTeam(dir, "15");
  if (HasFatalFailure()) return;
  const std::string vrec = dir.File("run.vrec"), mcap = dir.File("run.mcap");
  const auto ex = test::RunVigil({"record", "export", vrec, "--mcap", mcap});
  ASSERT_EQ(ex.exit_code, 0) << ex.err;
  const auto check = test::RunShell("node " + test::SourcePath("tests/mcap/check_mcap.mjs") + " " +
                                    mcap + " /vigil/AgentState");
  ASSERT_EQ(check.exit_code, 0) << check.err;
  std::cout << "[mcap check] " << check.out;
  const auto j = nlohmann::json::parse(check.out);

  const auto rec = io::ReadRecording(vrec);
  std::set<std::string> topics, schemas = {"foxglove.Log", "foxglove.SceneUpdate"};
  std::map<std::string, std::uint64_t> per_topic, per_channel;  // payload field; MCAP topic
  std::set<std::uint64_t> steps_with_agents;
  for (const auto& r : rec.records) {
    const auto* field = r.GetReflection()->GetOneofFieldDescriptor(
        r, pb::Record::descriptor()->FindOneofByName("payload"));
    ASSERT_NE(field, nullptr);
    schemas.insert(field->message_type()->full_name());
    ++per_topic[field->name()];
    ++per_channel[std::string("/vigil/") + sim::TopicName(static_cast<sim::Topic>(r.topic()))];
    if (r.has_agent_state()) steps_with_agents.insert(r.step());
  }
  const std::size_t n_topics = per_topic.size();
  EXPECT_EQ(j["channels"], n_topics + 2) << "one per recorded topic + scene + events";
  EXPECT_EQ(j["statistics"]["channel_count"], n_topics + 2);
  EXPECT_EQ(j["schemas"], std::vector<std::string>(schemas.begin(), schemas.end()));
  EXPECT_EQ(j["schema_encodings"], (std::vector<std::string>{"jsonschema", "protobuf"}));
  const std::uint64_t expected =
      rec.records.size() + per_topic["mission_event"] + steps_with_agents.size();
  EXPECT_EQ(j["messages"], expected);
  EXPECT_EQ(j["statistics"]["message_count"], expected);
  EXPECT_EQ(j["stream_messages"], expected);
  for (const auto& [topic, n] : per_channel) EXPECT_EQ(j["per_topic"][topic], n) << topic;
  EXPECT_EQ(j["per_topic"]["/vigil/AgentState"], per_topic["agent_state"]);
  EXPECT_EQ(j["decoded"], expected) << "every message decodes with its schema";
  EXPECT_EQ(j["keys_not_in_schema"].size(), 0u) << j["keys_not_in_schema"].dump();
  EXPECT_EQ(j["per_topic"]["/foxglove/scene"], steps_with_agents.size());
  EXPECT_EQ(j["chunks"], j["statistics"]["chunk_count"]);
  EXPECT_GE(j["chunks"].get<int>(), 1);
  EXPECT_EQ(j["seek"]["messages"], j["seek"]["expected"]) << "seeking through the indexes";
  EXPECT_GT(j["seek"]["messages"].get<int>(), 0);
  EXPECT_TRUE(j["data_crc_ok"].get<bool>());
  // Stationary agents, depots (the base among them), agents and the roads, if any.
  EXPECT_GE(j["scene_entities"].get<int>(), 3);

  // The decoded sample against the first agent_state line `vigil record dump` prints.
  const auto dump = test::RunVigil({"record", "dump", vrec});
  ASSERT_EQ(dump.exit_code, 0) << dump.err;
  std::istringstream lines(dump.out);
  nlohmann::json first;
  for (std::string line; std::getline(lines, line);)
    if (line.find("\"agent_state\"") != std::string::npos) {
      first = nlohmann::json::parse(line);
      break;
    }
  ASSERT_FALSE(first.is_null()) << "no agent_state in the dump";
  const auto& sample = j["sample"];
  EXPECT_EQ(sample["schema"], "vigil.pb.AgentStatePb");
  EXPECT_EQ(sample["log_time"], std::to_string(std::llround(first.value("time", 0.0) * 1e9)));
  EXPECT_EQ(sample["publish_time"], first.value("wall_ns", std::string("0")));
  EXPECT_EQ(sample["sequence"], std::stoull(first.value("seq", std::string("0"))));
  const auto& want = first["agent_state"];
  ASSERT_GE(want.size(), 3u) << want.dump();
  for (const auto& [key, value] : want.items()) {
    ASSERT_TRUE(sample["message"].contains(key)) << key << " missing in " << sample.dump();
    if (value.is_number())
      EXPECT_DOUBLE_EQ(sample["message"][key].get<double>(), value.get<double>()) << key;
    else
      EXPECT_EQ(sample["message"][key], value) << key;
  }
}

TEST(McapExport, APursuitRunsBeliefIsOneMoreChannelThatDecodes) {
  const std::string missing = NodeMissing();
  if (!missing.empty()) GTEST_SKIP() << "SKIPPED, no third-party MCAP reader: " << missing;
  test::ScratchDir dir("mcap-pursuit");
  const auto run =
      test::RunVigil({"run", test::SourcePath("sim/scenarios/pursuit-A2.json"), "--in-process",
                      "--quiet", "--mission-time", "10", "--out", dir.path()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string vrec = dir.File("run.vrec"), mcap = dir.File("run.mcap");
  ASSERT_EQ(test::RunVigil({"record", "export", vrec, "--mcap", mcap}).exit_code, 0);
  const auto check = test::RunShell("node " + test::SourcePath("tests/mcap/check_mcap.mjs") + " " +
                                    mcap + " /vigil/PursuitBelief");
  ASSERT_EQ(check.exit_code, 0) << check.err;
  const auto j = nlohmann::json::parse(check.out);
  std::uint64_t beliefs = 0;
  for (const auto& r : io::ReadRecording(vrec).records) beliefs += r.has_pursuit_belief();
  EXPECT_GT(beliefs, 0u);
  EXPECT_EQ(j["per_topic"]["/vigil/PursuitBelief"], beliefs);
  EXPECT_EQ(j["sample"]["schema"], "vigil.pb.PursuitBeliefPb");
  EXPECT_EQ(j["decoded"], j["messages"]) << "every message decodes with its schema";
  EXPECT_EQ(j["keys_not_in_schema"].size(), 0u) << j["keys_not_in_schema"].dump();
}

TEST(McapExport, NotARecordingIsAnErrorNamingTheFileAndLeavesNoFile) {
  test::ScratchDir dir("mcapbad");
  test::WriteTextFile(dir.File("x.vrec"), "not a recording");
  const auto r =
      test::RunVigil({"record", "export", dir.File("x.vrec"), "--mcap", dir.File("x.mcap")});
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find(dir.File("x.vrec")), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("x.mcap")));
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

TEST(McapExport, ARecordingWithoutSchemasIsRefusedAndAnOlderFileStays) {
  test::ScratchDir dir("mcapnoschema");
  RunVisitationTeam(dir, "2");
  if (HasFatalFailure()) return;
  auto rec = io::ReadRecording(dir.File("run.vrec"));
  ASSERT_FALSE(io::RecordingToMcap(rec, "run.vrec").empty());
  rec.header.clear_descriptors();
  try {
    (void)io::RecordingToMcap(rec, "run.vrec");
    FAIL() << "exported without schemas";
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.file(), "run.vrec");
    EXPECT_EQ(e.field(), "header.descriptors");
  }
  // Through the command: a recording whose file is cut inside its header.
  const std::string cut = dir.File("cut.vrec");
  std::filesystem::copy_file(dir.File("run.vrec"), cut);
  std::filesystem::resize_file(cut, 20);
  test::WriteTextFile(dir.File("old.mcap"), "older export");
  const auto r = test::RunVigil({"record", "export", cut, "--mcap", dir.File("old.mcap")});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find(cut), std::string::npos) << r.err;
  EXPECT_EQ(test::ReadTextFile(dir.File("old.mcap")), "older export");
  // Exporting over the recording itself is refused before anything is written.
  const auto size = std::filesystem::file_size(dir.File("run.vrec"));
  const auto self = test::RunVigil(
      {"record", "export", dir.File("run.vrec"), "--mcap", dir.path() + "/./run.vrec"});
  EXPECT_EQ(self.exit_code, 2) << self.err;
  EXPECT_NE(self.err.find("overwrite"), std::string::npos) << self.err;
  EXPECT_EQ(std::filesystem::file_size(dir.File("run.vrec")), size);
}

}  // namespace
}  // namespace vigil
