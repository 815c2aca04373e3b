#include "tools/common/cli.h"

#include <gtest/gtest.h>

#include "tests/support/test_support.h"

namespace vigil::cli {
namespace {

struct Fixture {
  std::string scenario, heuristic = "edf";
  double horizon = 100;
  std::vector<int> depths{1, 2};
  bool exact = false;
  ArgParser parser{"vigil t", "test"};
  Fixture() {
    parser.Positional("SCENARIO", "file", &scenario);
    parser.Option("heuristic", "h", &heuristic);
    parser.Choices("heuristic", {"edf", "mm1"});
    parser.Option("horizon", "t", &horizon);
    parser.Option("depths", "d", &depths);
    parser.Switch("exact", "e", &exact);
  }
};

TEST(ArgParser, ParsesTypedOptions) {
  Fixture f;
  f.parser.Parse({"s.json", "--heuristic", "mm1", "--horizon=50", "--depths", "3,4,5", "--exact"});
  EXPECT_EQ(f.scenario, "s.json");
  EXPECT_EQ(f.heuristic, "mm1");
  EXPECT_DOUBLE_EQ(f.horizon, 50);
  EXPECT_EQ(f.depths, (std::vector<int>{3, 4, 5}));
  EXPECT_TRUE(f.exact);
  EXPECT_TRUE(f.parser.Given("horizon"));
}

TEST(ArgParser, RejectsBadInputWithClearMessages) {
  {
    Fixture f;
    EXPECT_THROW(f.parser.Parse({"s.json", "--bogus", "1"}), UsageError);
  }
  {
    Fixture f;
    EXPECT_THROW(f.parser.Parse({"s.json", "--horizon", "ten"}), UsageError);
  }
  {
    Fixture f;
    try {
      f.parser.Parse({"s.json", "--heuristic", "xyz"});
      FAIL();
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find("edf|mm1"), std::string::npos);
    }
  }
  {
    Fixture f;
    EXPECT_THROW(f.parser.Parse({}), UsageError);  // missing SCENARIO
  }
  {
    Fixture f;
    EXPECT_THROW(f.parser.Parse({"s.json", "--horizon"}), UsageError);
  }
}

TEST(VigilCli, UnknownCommandExitsTwo) {
  const auto r = test::RunVigil({"no-such-command"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown command"), std::string::npos);
}

TEST(VigilCli, VersionPrintsRevision) {
  const auto r = test::RunVigil({"version"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out.rfind("vigil ", 0), 0u);
}

}  // namespace
}  // namespace vigil::cli

namespace vigil::cli {
namespace {

TEST(ArgParser, HelpIsAnExceptionCarryingTheUsage) {
  Fixture f;
  try {
    f.parser.Parse({"--help"});
    FAIL() << "no HelpRequested";
  } catch (const HelpRequested& h) {
    EXPECT_NE(std::string(h.usage()).find("--heuristic edf|mm1"), std::string::npos);
  }
}

TEST(VigilCli, EverySubCommandAnswersHelpWithUsageAndExitZero) {
  for (const char* cmd :
       {"visit", "tours", "place", "marsupial", "run", "launch", "record", "report", "sweep"}) {
    const auto r = test::RunVigil({cmd, "--help"});
    EXPECT_EQ(r.exit_code, 0) << cmd << ": " << r.err;
    EXPECT_NE(r.out.find("usage: vigil"), std::string::npos) << cmd << ": " << r.out;
  }
}

}  // namespace
}  // namespace vigil::cli
