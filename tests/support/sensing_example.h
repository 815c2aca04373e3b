#pragma once
/// \file
/// The sensing mission the tests fly (docs/sensing.md, "Measured"): Figure 4.2's graph with the
/// object ten times faster, one agent per location, noisy sensors (variances 2000, 3000, 4000),
/// placed by misclassification and written by `vigil place` with the sensing template.

#include <string>

#include <nlohmann/json.hpp>

#include "tests/support/test_support.h"

namespace vigil::test {

struct SensingExample {
  std::string scenario;  ///< the written mission
  nlohmann::json walk;   ///< `vigil place --walk` of the same placement (when walk_steps > 0)
};

inline SensingExample PlaceSensingExample(const ScratchDir& dir, int walk_steps) {
  auto graph =
      nlohmann::json::parse(ReadTextFile(SourcePath("sim/scenarios/placement-fig4-2.json")));
  graph["object_speed"] = 10;
  graph["forbid_colocation"] = true;
  WriteTextFile(dir.File("graph.json"), graph.dump());
  const auto r = RunVigil({"place", dir.File("graph.json"), "--objective", "misclassification",
                           "--agents", "2000,3000,4000", "--walk", std::to_string(walk_steps),
                           "--json", dir.File("place.json"), "--write-scenario", dir.File("s.json"),
                           "--template", SourcePath("sim/scenarios/sensing-template.json")});
  if (r.exit_code != 0) return {"", r.err};
  const auto doc = nlohmann::json::parse(ReadTextFile(dir.File("place.json")));
  return {dir.File("s.json"), walk_steps > 0 ? doc["schemes"][0]["walk"] : nlohmann::json()};
}

}  // namespace vigil::test
