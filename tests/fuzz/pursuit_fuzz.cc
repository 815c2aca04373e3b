// Fuzzes the pursuit scenario path: strict JSON, then the conversion and validation of the
// `pursuit` section. Every input either converts or raises InputError; a converted problem flies
// a very short mission without crashing, in the sweep's event-driven loop and as the runtime's
// "pursuit" mission (runtime conversion, mission validation, world/sensors/planner in one process).
#include "scenario.pb.h"
#include "services/convert/pursuit_convert.h"
#include "services/convert/runtime_convert.h"
#include "services/io/input_error.h"
#include "services/io/json_message.h"
#include "sim/in_process_runner.h"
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
  try {
    // The same input as a runtime mission, bounded: at most 20 steps and a small search.
    pb::Scenario rt = scenario;
    auto* r = rt.mutable_runtime();
    r->set_mission("pursuit");
    r->set_variant("central");
    r->set_mission_time(1.0);
    if (!(r->step() >= 0.05)) r->set_step(0.05);
    auto* ps = rt.mutable_pursuit();
    if (!(ps->search_depth() <= 0.3)) ps->set_search_depth(0.3);
    ps->set_planner_work_limit(2000);
    ps->set_planner_time_limit(0.0);
    if (ps->local_search_init() > 2) ps->set_local_search_init(2);
    const auto spec = convert::ToMissionSpec(rt, "fuzz-input");
    sim::RunInProcess(spec, nullptr, nullptr);
  } catch (const io::InputError&) {
  }
}

}  // namespace vigil::fuzz
