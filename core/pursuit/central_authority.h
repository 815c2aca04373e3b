#pragma once
/// \file
/// What the central authority knows (seed Algorithm 3.5, lines 9-18): only what mobile agents
/// learn by querying stationary agents when they arrive: the latest detection, and recent queries
/// that reported no detection since it. Detections older than t_stale are dropped (§3.3.5.2).
///
/// Departure (docs/seed-notes.md §3.3): the printed loop clears T_U, N_U before the loop that
/// should prune them; here stale empty queries (older than tau - t_stale) are pruned every step,
/// the detection is dropped alone when stale, and empty queries older than the latest detection
/// (which cannot constrain paths that start at it) are dropped when a newer detection arrives.
/// A capture, which the capturing agent reports, clears the knowledge: the next intruder is new.

#include <optional>
#include <vector>

#include "core/pursuit/intruder_paths.h"

namespace vigil::pursuit {

/// A stationary agent's answer to a query at `time`: the time of its latest detection, if any.
struct QueryAnswer {
  int node = -1;
  double time = 0.0;
  std::optional<double> latest_detection;
};

class CentralAuthority {
 public:
  explicit CentralAuthority(double stale_time = 0.0) : stale_(stale_time) {}

  /// Folds the answers of the queries made at `now` (lines 9-18).
  void Update(const std::vector<QueryAnswer>& answers, double now);
  /// A mobile agent captured the intruder above `node` at `time`: older detections (and that
  /// one) belong to captured intruders and are ignored from now on.
  void OnCapture(int node, double time);

  /// The latest detection (node < 0: none or stale).
  const Detection& latest() const { return latest_; }
  const std::vector<EmptyQuery>& empty_queries() const { return empty_; }
  double stale_time() const { return stale_; }

 private:
  double stale_;
  Detection latest_{-1, 0.0};
  bool OfCaptured(int node, double time) const;
  double cutoff_ = -1.0;  // detections before this time are of captured intruders
  int cutoff_node_ = -1;
  std::vector<EmptyQuery> empty_;
};

}  // namespace vigil::pursuit
