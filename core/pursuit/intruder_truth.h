#pragma once
/// \file
/// Ground truth of the intruders (seed §3.3.2, §3.3.7): one at a time; each enters at a node
/// drawn from the Markov model's initial distribution, draws one speed V (3.42) and walks the
/// road network by the Markov model at that speed. Every node it passes is a detection by that
/// node's stationary agent; it is captured when a mobile agent is loitering above a node it drives
/// into (not the node it appears at), and lost when it reaches the base. A new intruder enters the
/// moment the previous one is captured or lost. Intruder k draws from its own stream MakeRng(seed,
/// k), so its entry, speed and walk do not depend on what the planner did (common random numbers
/// across planners).

#include <cstdint>
#include <vector>

#include "core/common/rng.h"
#include "core/pursuit/intruder_model.h"
#include "core/pursuit/road_network.h"

namespace vigil::pursuit {

struct IntruderEvent {
  enum class Kind { kEnter, kPass, kCaptured, kLost };
  Kind kind = Kind::kPass;
  int intruder = 0;  ///< 0-based count of intruders
  int node = -1;
  double time = 0.0;
  double speed = 0.0;
};

const char* IntruderEventName(IntruderEvent::Kind kind);

class IntruderTruth {
 public:
  IntruderTruth(const RoadNetwork& roads, const IntruderModel& model, std::uint64_t seed);

  /// Moves the intruders through (now, t]; `loitered` are the nodes a mobile agent is loitering
  /// above during that whole interval. Returns the events in time order. The first call also
  /// makes the first intruder enter at time 0.
  std::vector<IntruderEvent> AdvanceTo(double t, const std::vector<int>& loitered);

  /// The stationary agent at `node` answers a query: its latest detection at or before `t`.
  std::optional<double> LatestDetection(int node) const;

  int entered() const { return entered_; }
  int captured() const { return captured_; }
  int lost() const { return lost_; }
  double now() const { return now_; }

 private:
  void Enter(double time, std::vector<IntruderEvent>* events);
  void Pass(int node, double time, const std::vector<int>& loitered,
            std::vector<IntruderEvent>* events);

  const RoadNetwork& roads_;
  const IntruderModel& model_;
  std::uint64_t seed_;
  Rng rng_;
  double now_ = 0.0;
  bool started_ = false;
  int entered_ = 0, captured_ = 0, lost_ = 0;
  int node_ = -1, next_ = -1;
  double speed_ = 0.0, next_time_ = 0.0;
  std::vector<std::optional<double>> latest_;
};

}  // namespace vigil::pursuit
