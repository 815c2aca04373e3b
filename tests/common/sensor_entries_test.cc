// Road junctions written by `vigil place --write-scenario` are not visited, and errors still point
// at the entry's index in the file.
#include "services/convert/sensor_entries.h"

#include <gtest/gtest.h>

#include "scenario.pb.h"
#include "services/convert/runtime_convert.h"
#include "services/convert/visitation_convert.h"
#include "services/io/input_error.h"
#include "services/io/json_message.h"

namespace vigil::convert {
namespace {

pb::Scenario Parse(const std::string& json) {
  pb::Scenario s;
  io::ParseJsonMessage(json, "junctions.json", &s);
  return s;
}

constexpr const char* kWithJunction = R"({"stationary": [
  {"id": 1, "position": {"x": 0, "y": 0}, "deadline": 20},
  {"id": 2, "position": {"x": 5, "y": 0}, "junction": true},
  {"id": 3, "position": {"x": 0, "y": 5}, "deadline": 20},
  {"id": 4, "position": {"x": 5, "y": 5}, "deadline": DEADLINE}],
  "mobile": [{"id": 1, "speed": 1}]})";

std::string WithDeadline(const std::string& d) {
  std::string s = kWithJunction;
  s.replace(s.find("DEADLINE"), 8, d);
  return s;
}

TEST(SensorEntries, VisitationSkipsJunctions) {
  const auto v = ToVisitationScenario(Parse(WithDeadline("20")), "junctions.json");
  ASSERT_EQ(v.problem.objects.size(), 3u);
  EXPECT_EQ(v.problem.objects[0].id, 1u);
  EXPECT_EQ(v.problem.objects[1].id, 3u);
  EXPECT_EQ(v.problem.objects[2].id, 4u);
}

TEST(SensorEntries, RuntimeMissionSkipsJunctions) {
  std::string json = WithDeadline("20");
  json.insert(json.rfind('}'),
              R"(, "depots": [{"id": 1, "position": {"x": 2, "y": 2}, "is_base": true}])");
  const auto spec = ToMissionSpec(Parse(json), "junctions.json");
  ASSERT_EQ(spec.stationary.size(), 3u);
  EXPECT_EQ(spec.stationary[1].id, 3u);
}

TEST(SensorEntries, ErrorsNameTheIndexInTheFile) {
  try {
    ToVisitationScenario(Parse(WithDeadline("-1")), "junctions.json");
    FAIL() << "negative deadline accepted";
  } catch (const io::InputError& e) {
    // Entry 3 of the file is the third sensor (index 2 after skipping the junction).
    EXPECT_EQ(e.field(), "stationary[3].deadline") << e.what();
  }
}

TEST(SensorEntries, RewritesEveryIndexedMention) {
  const auto s = Parse(WithDeadline("20"));
  const auto entries = SensorEntries(s);
  const FieldError e = ToFileIndex(
      {"stationary[1].id", "an id not used by stationary[2]", "stationary[0]"}, entries);
  EXPECT_EQ(e.field, "stationary[2].id");
  EXPECT_EQ(e.expected, "an id not used by stationary[3]");
  EXPECT_EQ(e.got, "stationary[0]");
}

}  // namespace
}  // namespace vigil::convert
