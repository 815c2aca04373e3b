#include "core/pursuit/intruder_truth.h"

#include <algorithm>

namespace vigil::pursuit {

const char* IntruderEventName(IntruderEvent::Kind kind) {
  switch (kind) {
    case IntruderEvent::Kind::kEnter:
      return "enter";
    case IntruderEvent::Kind::kPass:
      return "pass";
    case IntruderEvent::Kind::kCaptured:
      return "captured";
    case IntruderEvent::Kind::kLost:
      return "lost";
  }
  return "?";
}

IntruderTruth::IntruderTruth(const RoadNetwork& roads, const IntruderModel& model,
                             std::uint64_t seed)
    : roads_(roads),
      model_(model),
      seed_(seed),
      rng_(MakeRng(seed, 0)),
      latest_(static_cast<std::size_t>(roads.node_count())) {}

std::optional<double> IntruderTruth::LatestDetection(int node) const {
  return latest_[static_cast<std::size_t>(node)];
}

void IntruderTruth::Enter(double time, std::vector<IntruderEvent>* events) {
  rng_ = MakeRng(seed_, static_cast<std::uint64_t>(entered_) + 1);
  node_ = model_.SampleEntry(rng_);
  speed_ = model_.speed().Sample(rng_);
  events->push_back({IntruderEvent::Kind::kEnter, entered_, node_, time, speed_});
  ++entered_;
  // Appearing at a node is a detection there but not a capture: only an intruder that drives
  // into a node under a loitering agent is captured (otherwise an agent parked above a likely
  // entry node captured a chain of new intruders at one instant).
  Pass(node_, time, {}, events);
}

void IntruderTruth::Pass(int node, double time, const std::vector<int>& loitered,
                         std::vector<IntruderEvent>* events) {
  const int id = entered_ - 1;
  node_ = node;
  if (roads_.IsBase(node)) {
    ++lost_;
    events->push_back({IntruderEvent::Kind::kLost, id, node, time, speed_});
    Enter(time, events);
    return;
  }
  latest_[static_cast<std::size_t>(node)] = time;
  events->push_back({IntruderEvent::Kind::kPass, id, node, time, speed_});
  if (std::find(loitered.begin(), loitered.end(), node) != loitered.end()) {
    ++captured_;
    events->push_back({IntruderEvent::Kind::kCaptured, id, node, time, speed_});
    Enter(time, events);
    return;
  }
  next_ = model_.SampleNext(roads_, node, rng_);
  const double length = roads_.RoadLength(node, next_);
  next_time_ = time + (length > 0.0 ? length : 0.0) / speed_;
}

std::vector<IntruderEvent> IntruderTruth::AdvanceTo(double t, const std::vector<int>& loitered) {
  std::vector<IntruderEvent> events;
  if (!started_) {
    started_ = true;
    Enter(0.0, &events);
  }
  // A capture or loss makes the next intruder enter at the same instant; an entry into a node
  // with a loitering agent is a capture too. Guard against an endless chain at one instant.
  int guard = 0;
  while (next_time_ <= t && guard < 1000000) {
    ++guard;
    Pass(next_, next_time_, loitered, &events);
  }
  now_ = t;
  return events;
}

}  // namespace vigil::pursuit
