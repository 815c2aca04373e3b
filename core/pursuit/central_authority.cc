#include "core/pursuit/central_authority.h"

#include <algorithm>

namespace vigil::pursuit {

void CentralAuthority::Update(const std::vector<QueryAnswer>& answers, double now) {
  // Lines 9-11: the most recent detection wins.
  for (const auto& a : answers) {
    if (!a.latest_detection || OfCaptured(a.node, *a.latest_detection)) continue;
    if (latest_.node < 0 || *a.latest_detection > latest_.time)
      latest_ = {a.node, *a.latest_detection};
  }
  // Lines 12-16 (corrected): drop a stale detection; prune stale empty queries and those that
  // predate the detection.
  if (latest_.node >= 0 && latest_.time + stale_ < now) latest_ = {-1, 0.0};
  const double detection_time = latest_.node >= 0 ? latest_.time : -1.0;
  std::erase_if(empty_, [&](const EmptyQuery& q) {
    return q.time <= now - stale_ || q.time <= detection_time;
  });
  // Lines 17-18: queries without a detection newer than the known one.
  for (const auto& a : answers) {
    const bool is_latest =
        latest_.node == a.node && a.latest_detection && *a.latest_detection == latest_.time;
    if (!is_latest) empty_.push_back({a.node, a.time});
  }
}

bool CentralAuthority::OfCaptured(int node, double time) const {
  return time < cutoff_ || (time == cutoff_ && node == cutoff_node_);
}

void CentralAuthority::OnCapture(int node, double time) {
  cutoff_ = time;
  cutoff_node_ = node;
  latest_ = {-1, 0.0};
  empty_.clear();
}

}  // namespace vigil::pursuit
