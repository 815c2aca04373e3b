// Fuzzes the visitation scenario path end to end: strict JSON -> conversion -> Validate, and for
// inputs that pass, a short heuristic run and a budgeted exact search (weird but valid numbers
// must not crash the core). Every input either runs or raises InputError.
#include "core/visitation/visitation_solver.h"
#include "scenario.pb.h"
#include "services/convert/visitation_convert.h"
#include "services/io/input_error.h"
#include "services/io/json_message.h"
#include "tests/fuzz/fuzz_driver.h"

namespace vigil::fuzz {

const char* SeedCorpusDir() { return "tests/fuzz/corpus/visitation"; }

void FuzzOne(const std::uint8_t* data, std::size_t size) {
  const std::string json(reinterpret_cast<const char*>(data), size);
  pb::Scenario scenario;
  convert::VisitationScenario sc;
  try {
    io::ParseJsonMessage(json, "fuzz-input", &scenario);
    sc = convert::ToVisitationScenario(scenario, "fuzz-input");
  } catch (const io::InputError&) {
    return;  // expected for bad input: the error names the input and the field
  }
  if (sc.problem.size() > 6) return;  // keep each iteration cheap
  visitation::SimulationOptions o;
  o.horizon = 20 * sc.problem.MinDeadline();
  o.max_steps = 200;
  visitation::Heuristic h = sc.heuristic;
  if (h.depth > 3) h.depth = 3;
  (void)visitation::Solve(sc.problem, {.heuristic = h, .simulation = o},
                          StopCondition::AfterWork(20000));
  (void)visitation::Solve(sc.problem, {.method = visitation::VisitationMethod::kExact},
                          StopCondition::AfterWork(500));
}

}  // namespace vigil::fuzz
