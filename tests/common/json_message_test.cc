// The strict scenario reader: bad input is an InputError naming file and field.
#include "services/io/json_message.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "scenario.pb.h"
#include "services/io/input_error.h"
#include "tests/support/test_support.h"

namespace vigil {
namespace {

io::InputError ParseError(const std::string& json) {
  pb::Scenario s;
  try {
    io::ParseJsonMessage(json, "case.json", &s);
  } catch (const io::InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for " << json;
  return io::InputError("", "", "");
}

TEST(JsonMessage, ParsesValidScenario) {
  pb::Scenario s;
  io::ParseJsonMessage(
      R"({"name":"a","stationary":[{"id":1,"position":{"x":1,"y":2},"deadline":3}]})", "x", &s);
  ASSERT_EQ(s.stationary_size(), 1);
  EXPECT_DOUBLE_EQ(s.stationary(0).position().y(), 2.0);
}

TEST(JsonMessage, UnknownFieldNamesTheField) {
  const auto e = ParseError(R"({"name":"a","stationery":[]})");
  EXPECT_EQ(e.file(), "case.json");
  EXPECT_EQ(e.field(), "stationery");
  EXPECT_NE(std::string(e.what()).find("unknown field"), std::string::npos) << e.what();
}

TEST(JsonMessage, WrongTypeNamesThePathAndExpectation) {
  const auto e = ParseError(R"({"stationary":[{"id":1},{"id":2,"deadline":"soon"}]})");
  EXPECT_EQ(e.field(), "stationary[1].deadline") << e.what();
  EXPECT_NE(e.detail().find("expected a number"), std::string::npos) << e.what();
}

TEST(JsonMessage, MalformedJsonIsAnErrorNotACrash) {
  const auto e = ParseError(R"({"stationary":[{"id":1,)");
  EXPECT_EQ(e.file(), "case.json");
  EXPECT_FALSE(e.detail().empty());
}

TEST(JsonMessage, MissingFileSaysCannotRead) {
  pb::Scenario s;
  try {
    io::LoadJsonMessage("/nonexistent/dir/s.json", &s);
    FAIL();
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot read"), std::string::npos);
  }
}

TEST(JsonMessage, AtomicWriteLeavesNoTemporaryAndFailsCleanly) {
  test::ScratchDir dir;
  io::WriteFileAtomic(dir.File("a.txt"), "hello");
  EXPECT_EQ(test::ReadTextFile(dir.File("a.txt")), "hello");
  int entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    (void)e;
    ++entries;
  }
  EXPECT_EQ(entries, 1);
  EXPECT_THROW(io::WriteFileAtomic(dir.File("no/such/dir/b.txt"), "x"), std::runtime_error);
}

}  // namespace
}  // namespace vigil

namespace vigil {
namespace {

TEST(JsonMessage, UnknownNestedFieldHasItsPath) {
  const auto e = ParseError(R"({"stationary":[{"id":1,"dedline":2}]})");
  EXPECT_EQ(e.field(), "stationary[0].dedline") << e.what();
}

TEST(JsonMessage, NegativeIdIsRejectedWithExpectation) {
  const auto e = ParseError(R"({"stationary":[{"id":-1}]})");
  EXPECT_EQ(e.field(), "stationary[0].id") << e.what();
  EXPECT_NE(e.detail().find("expected an integer"), std::string::npos) << e.what();
}

}  // namespace
}  // namespace vigil
