// Fuzzes the pursuit scenario path: strict JSON, then the conversion and validation of the
// `pursuit` section. Every input either converts or raises InputError; a converted problem flies
// a very short mission without crashing.
#include "scenario.pb.h"
#include "services/convert/pursuit_convert.h"
#include "services/io/input_error.h"
#include "services/io/json_message.h"
#include "sim/pursuit/pursuit_mission.h"
#include "tests/fuzz/fuzz_driver.h"

namespace vigil::fuzz {

const char* SeedCorpusDir() { return "tests/fuzz/corpus/pursuit"; }

void FuzzOne(const std::uint8_t* data, std::size_t size) {
  const std::string json(reinterpret_cast<const char*>(data), size);
  pb::Scenario scenario;
  try {
    io::ParseJsonMessage(json, "fuzz-input", &scenario);
    auto sc = convert::PursuitFromScenario(scenario, "fuzz-input");
    // Bound the work of one input: a short mission, a small search.
    auto& p = sc.problem;
    p.mission_time = std::min(p.mission_time, 2.0);
    p.search_depth = std::min(p.search_depth, 0.3);
    p.paths.max_paths = 200;
    p.local_search_init = std::min(p.local_search_init, 2);
    if (p.loiter_dwell < 0.05) p.loiter_dwell = 0.05;
    sim::PursuitMissionConfig config;
    config.planner = sc.planner;
    config.planner_work_limit = 2000;
    config.max_decisions = 100;
    sim::RunPursuitMission(p, config);
  } catch (const io::InputError&) {
  }
}

}  // namespace vigil::fuzz
