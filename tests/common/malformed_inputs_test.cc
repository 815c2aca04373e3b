// Malformed inputs, one row per class and command: the file (shipped as a fuzz seed under
// tests/fuzz/corpus/), the command, the exit code and the words the message must contain. Every
// row ran the real `vigil`; none may crash, hang or be accepted silently (issue 11).
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/support/test_support.h"

namespace vigil {
namespace {

struct Row {
  std::string name;               ///< the class of mistake
  std::vector<std::string> args;  ///< vigil's arguments; "@x" = SourcePath("tests/fuzz/corpus/x")
  int exit_code;
  std::vector<std::string> words;     ///< in stderr (exit 2) or stdout
  std::vector<std::string> absent{};  ///< must not appear
};

std::string Corpus(const std::string& name) {
  return test::SourcePath("tests/fuzz/corpus/" + name);
}

std::vector<Row> Rows() {
  const std::string team = test::SourcePath("sim/scenarios/visitation-team.json");
  const std::string fuel = test::SourcePath("sim/scenarios/fuel-two-prices.json");
  return {
      // visit
      {"visit: duplicate key",
       {"visit", "@visitation/bad-duplicate-key.json"},
       2,
       {"stationary[0].deadline", "given twice"}},
      {"visit: null position",
       {"visit", "@visitation/bad-null-position.json"},
       2,
       {"stationary[1].position", "null"}},
      {"visit: two objects 1e-12 apart",
       {"visit", "@visitation/bad-close-points.json"},
       2,
       {"stationary[2].position", "distinct"}},
      {"visit: UTF-8 BOM", {"visit", "@visitation/bad-bom.json"}, 2, {"byte-order mark"}},
      {"visit: object where a list belongs",
       {"visit", "@visitation/bad-stationary-object.json"},
       2,
       {"stationary", "expected a list"},
       {"deadline"}},
      {"visit: syntax error",
       {"visit", "@visitation/bad-syntax.json"},
       2,
       {"malformed JSON at line 34"}},
      {"visit: empty file", {"visit", "@visitation/bad-empty.json"}, 2, {"empty"}},
      {"visit: duplicate id",
       {"visit", "@visitation/bad-duplicate-id.json"},
       2,
       {"stationary[1].id", "also stationary[0]"}},
      {"visit: a directory", {"visit", "@visitation"}, 2, {"is a directory"}},
      {"visit: missing file", {"visit", "@visitation/no-such-file.json"}, 2, {"cannot read"}},
      // tours
      {"tours: duplicate id",
       {"tours", "--quiet", "@scenario/bad-tours-duplicate-id.json"},
       2,
       {"stationary[1].id", "also stationary[0]"}},
      {"tours: two objects 1e-12 apart",
       {"tours", "--quiet", "@scenario/bad-tours-close-points.json"},
       2,
       {"stationary[2].position", "distinct"}},
      {"tours: numbers as people write them",
       {"tours", "--quiet", "@scenario/bad-tours-number.json"},
       2,
       {"mobile[0].initial_fuel", "19.8]"},
       {"19.800000000000001"}},
      {"tours: null object",
       {"tours", "--quiet", "@scenario/bad-tours-null.json"},
       2,
       {"fuel", "null"}},
      {"tours: negative time budget",
       {"tours", "--quiet", fuel, "--time-budget", "-1"},
       2,
       {"--time-budget"}},
      // place
      {"place: duplicate key",
       {"place", "@placement/bad-duplicate-key.json"},
       2,
       {"edges[0].length", "given twice"}},
      {"place: object where a list belongs",
       {"place", "@placement/bad-nodes-object.json"},
       2,
       {"nodes", "expected a list"}},
      // marsupial
      {"marsupial: huge start",
       {"marsupial", "@marsupial/bad-huge-start.json"},
       2,
       {"carrier_start", "within"}},
      {"marsupial: null agent",
       {"marsupial", "@marsupial/bad-null-carrier.json"},
       2,
       {"carrier", "null"}},
      // run
      {"run: runtime.step 0",
       {"run", "--in-process", "@scenario/bad-runtime-step-zero.json"},
       2,
       {"runtime.step"}},
      {"run: duplicate key",
       {"run", "--in-process", "@scenario/bad-runtime-duplicate-key.json"},
       2,
       {"runtime.mission_time", "given twice"}},
      {"run: two stationary agents 1e-12 apart",
       {"run", "--in-process", "@scenario/bad-runtime-close-points.json"},
       2,
       {"stationary[1].position", "distinct"}},
      {"run: --mission-time -3",
       {"run", "--in-process", team, "--mission-time", "-3"},
       2,
       {"--mission-time", "> 0"}},
      // launch (refused before any process starts)
      {"launch: runtime.step 0",
       {"launch", "@scenario/bad-runtime-step-zero.json"},
       2,
       {"runtime.step"}},
      {"launch: runtime.sensors_per_process 0",
       {"launch", "@scenario/bad-runtime-sensors-zero.json"},
       2,
       {"runtime.sensors_per_process"}},
      {"launch: --mission-time -3",
       {"launch", team, "--mission-time", "-3"},
       2,
       {"--mission-time", "> 0"}},
      {"launch: missing --profile",
       {"launch", team, "--profile", "@no-such-profile.xml"},
       2,
       {"no-such-profile.xml", "cannot read"}},
      {"launch: non-XML --profile", {"launch", team, "--profile", team}, 2, {"not an XML file"}},
      {"launch: negative --rate", {"launch", team, "--rate", "-1"}, 2, {"--rate"}},
      {"launch: --discovery-timeout 0",
       {"launch", team, "--discovery-timeout", "0"},
       2,
       {"--discovery-timeout", "> 0"}},
      // sweep
      {"sweep: duplicate key",
       {"sweep", "@pursuit/bad-duplicate-key.json", "--depths", "0.3"},
       2,
       {"stationary[0].deadline", "given twice"}},
      {"sweep: object where a list belongs",
       {"sweep", "@pursuit/bad-stationary-object.json", "--depths", "0.3"},
       2,
       {"stationary", "expected a list"}},
  };
}

class MalformedInput : public ::testing::TestWithParam<Row> {};

TEST_P(MalformedInput, IsRefusedClearly) {
  const Row& row = GetParam();
  test::ScratchDir dir("malformed");
  std::vector<std::string> args;
  for (const auto& a : row.args) args.push_back(a.rfind('@', 0) == 0 ? Corpus(a.substr(1)) : a);
  if (args[0] == "run" || args[0] == "launch" || args[0] == "sweep") {
    args.push_back("--out");
    args.push_back(dir.File("out"));
  }
  const auto r = test::RunVigil(args);
  EXPECT_EQ(r.exit_code, row.exit_code)
      << row.name << "\nstdout: " << r.out << "\nstderr: " << r.err;
  const std::string text = r.err + r.out;
  for (const auto& w : row.words)
    EXPECT_NE(text.find(w), std::string::npos) << row.name << ": no \"" << w << "\" in: " << text;
  for (const auto& w : row.absent)
    EXPECT_EQ(text.find(w), std::string::npos) << row.name << ": \"" << w << "\" in: " << text;
  EXPECT_FALSE(std::filesystem::exists(dir.File("out/run.vrec"))) << "output left behind";
}

INSTANTIATE_TEST_SUITE_P(Classes, MalformedInput, ::testing::ValuesIn(Rows()),
                         [](const ::testing::TestParamInfo<Row>& row) {
                           std::string n;
                           for (char c : row.param.name)
                             n += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
                           return n;
                         });

}  // namespace
}  // namespace vigil
