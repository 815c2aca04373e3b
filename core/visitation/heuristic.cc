#include "core/visitation/heuristic.h"

#include <cctype>

namespace vigil::visitation {

FinalVisit Heuristic::EffectiveFinalVisit() const {
  if (final_visit != FinalVisit::kAuto) return final_visit;
  return depth <= 1 ? FinalVisit::kAfterReset : FinalVisit::kBeforeReset;
}

std::string Heuristic::Name() const {
  switch (kind) {
    case HeuristicKind::kEarliestDeadline:
      return "edf";
    case HeuristicKind::kMaxMinSlack:
      return "mm" + std::to_string(depth);
    case HeuristicKind::kMaxSumSlack:
      return "ms" + std::to_string(depth);
  }
  return "?";
}

std::optional<Heuristic> ParseHeuristic(const std::string& name) {
  Heuristic h;
  if (name == "edf") return h;
  if (name.size() < 3 || name.size() > 4) return std::nullopt;
  const std::string prefix = name.substr(0, 2);
  if (prefix == "mm") {
    h.kind = HeuristicKind::kMaxMinSlack;
  } else if (prefix == "ms") {
    h.kind = HeuristicKind::kMaxSumSlack;
  } else {
    return std::nullopt;
  }
  int depth = 0;
  for (std::size_t i = 2; i < name.size(); ++i) {
    if (!std::isdigit(static_cast<unsigned char>(name[i]))) return std::nullopt;
    depth = depth * 10 + (name[i] - '0');
  }
  if (name[2] == '0' || depth < 1 || depth > kMaxDepth) return std::nullopt;
  h.depth = depth;
  return h;
}

}  // namespace vigil::visitation
