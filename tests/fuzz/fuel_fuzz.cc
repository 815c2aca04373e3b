// Fuzzes the fuel scenario path: strict JSON, conversion + validation, then a budgeted solve.
// Every input either is rejected with an InputError or solves without throwing (a logic_error
// from the replay or the purchase cross-check would be a bug and fails the fuzz test).
#include "core/fuel/tour_search.h"
#include "scenario.pb.h"
#include "services/convert/fuel_convert.h"
#include "services/io/input_error.h"
#include "services/io/json_message.h"
#include "tests/fuzz/fuzz_driver.h"

namespace vigil::fuzz {

const char* SeedCorpusDir() { return "tests/fuzz/corpus/scenario"; }

void FuzzOne(const std::uint8_t* data, std::size_t size) {
  const std::string json(reinterpret_cast<const char*>(data), size);
  pb::Scenario scenario;
  try {
    io::ParseJsonMessage(json, "fuzz-input", &scenario);
    auto sc = convert::FuelScenarioFromProto(scenario, "fuzz-input");
    sc.options.max_cycle_length = std::min<std::size_t>(sc.options.max_cycle_length, 6);
    (void)fuel::Solve(sc.problem, sc.options, StopCondition::AfterWork(300));
  } catch (const io::InputError&) {
    // Expected for malformed or invalid input.
  }
}

}  // namespace vigil::fuzz
