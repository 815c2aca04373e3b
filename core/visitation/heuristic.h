#pragma once
/// \file
/// Which visitation heuristic to run (seed §3.1.5): earliest deadline first (3.11) or a k-step
/// lookahead that maximises the minimum slack (3.13, 3.16) or the sum of slacks (3.14, 3.17).
///
/// Names used on the command line and in scenario files: `edf`, `mm1`, `ms1`, `mm2`, `ms2`, ...,
/// `mmK` / `msK` for any depth K >= 1 (e.g. `mm5`).

#include <optional>
#include <string>

namespace vigil::visitation {

enum class HeuristicKind {
  kEarliestDeadline,  ///< (3.11): go to the object with the least slack.
  kMaxMinSlack,       ///< (3.13)/(3.16) extended to k steps: maximise the minimum slack.
  kMaxSumSlack,       ///< (3.14)/(3.17) extended to k steps: maximise the sum of slacks.
};

/// How the lookahead scores the slack of the object reached by the last step of a candidate path.
///
/// The seed prints (3.16)/(3.17) with that object's slack *before* its reset (x_l - A - B), while
/// (3.13)/(3.14) printed literally reduce to nearest neighbour; the reading that reproduces
/// Figs. 3.1-3.4 scores a one-step move with the destination's slack *after* its reset (r_i).
/// See docs/seed-notes.md (§3.1).
enum class FinalVisit {
  kAuto,  ///< kAfterReset for depth 1, kBeforeReset for depth >= 2 (the reproducing reading).
  kBeforeReset,  ///< last destination counted at its slack on arrival (as printed in 3.16/3.17).
  kAfterReset,   ///< last destination counted at its revisit deadline r_l.
};

struct Heuristic {
  HeuristicKind kind = HeuristicKind::kEarliestDeadline;
  int depth = 1;  ///< Lookahead steps k (ignored by EDF).
  FinalVisit final_visit = FinalVisit::kAuto;
  bool prune = true;  ///< Branch and bound; false = full enumeration.

  /// The variant actually used (resolves kAuto from the depth).
  FinalVisit EffectiveFinalVisit() const;
  /// `edf`, `mm3`, `ms1`, ...
  std::string Name() const;
};

/// Parses `edf`, `mmK` or `msK` (K >= 1, at most kMaxDepth); nullopt when the name is not one.
std::optional<Heuristic> ParseHeuristic(const std::string& name);

/// Deepest lookahead accepted: (n-1)^k paths grow fast, and branch and bound is not magic.
inline constexpr int kMaxDepth = 12;

}  // namespace vigil::visitation
