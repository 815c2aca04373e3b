// Fuzzes the GRAPH.json reader of `vigil place` and the placement core behind it: every input
// either is rejected with an InputError naming the field, or is placed and timed without a crash.
#include "core/placement/solver.h"
#include "placement.pb.h"
#include "services/convert/placement_convert.h"
#include "services/io/input_error.h"
#include "services/io/json_message.h"
#include "tests/fuzz/fuzz_driver.h"

namespace vigil::fuzz {

const char* SeedCorpusDir() { return "tests/fuzz/corpus/placement"; }

void FuzzOne(const std::uint8_t* data, std::size_t size) {
  const std::string json(reinterpret_cast<const char*>(data), size);
  pb::PlacementGraph graph;
  try {
    io::ParseJsonMessage(json, "fuzz-input", &graph);
    for (auto e : {placement::Estimator::kMle, placement::Estimator::kMap}) {
      const auto in =
          convert::ToPlacementInput(graph, "fuzz-input", {}, e, placement::Objective::kPenalty);
      if (in.problem.graph.num_nodes > 12 || in.problem.NumAgents() > 4) return;
      const auto r = placement::Solve(in.problem, {}, StopCondition::AfterWork(2000));
      if (!r.assignment.empty()) {
        convert::ToScenario(in, r.assignment, placement::LocationRecurrenceTimes(in.problem.graph));
      }
    }
  } catch (const io::InputError&) {
    // Expected for malformed input: the error names the input and the field.
  }
}

}  // namespace vigil::fuzz
