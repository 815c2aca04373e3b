#include "core/visitation/visitation_problem.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace vigil::visitation {

Validation VisitationProblem::Validate() const {
  if (objects.size() < 2) {
    return FieldError{"stationary", "at least 2 stationary agents (the objects to visit)",
                      std::to_string(objects.size())};
  }
  std::map<std::uint32_t, std::size_t> seen;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const VisitObject& o = objects[i];
    if (o.id == 0) return FieldError{FieldPath("stationary", i, "id"), "an id >= 1", "0"};
    if (auto [it, fresh] = seen.emplace(o.id, i); !fresh) {
      return FieldError{
          FieldPath("stationary", i, "id"), "an id not used by another stationary agent",
          std::to_string(o.id) + " (also stationary[" + std::to_string(it->second) + "])"};
    }
    if (!std::isfinite(o.position.x()) || !std::isfinite(o.position.y())) {
      return FieldError{FieldPath("stationary", i, "position"), "finite coordinates x and y", ""};
    }
    if (!(std::isfinite(o.deadline) && o.deadline > 0)) {
      return FieldError{FieldPath("stationary", i, "deadline"), "a revisit deadline > 0",
                        PrintNumber(o.deadline)};
    }
    for (std::size_t k = 0; k < i; ++k) {
      if (SamePlace(objects[k].position, o.position)) {
        return FieldError{FieldPath("stationary", i, "position"),
                          "a position distinct from stationary[" + std::to_string(k) +
                              "]'s (closer than 1e-9 relative: one place)",
                          ""};
      }
    }
  }
  if (!(std::isfinite(speed) && speed > 0)) {
    return FieldError{"mobile[0].speed", "a speed > 0", PrintNumber(speed)};
  }
  if (start_id != 0 && seen.find(start_id) == seen.end()) {
    return FieldError{"mobile[0].start_stationary",
                      "the id of a stationary agent (or 0 for the first)",
                      std::to_string(start_id)};
  }
  return std::nullopt;
}

int VisitationProblem::StartIndex() const {
  if (start_id == 0) return 0;
  for (int i = 0; i < size(); ++i) {
    if (objects[static_cast<std::size_t>(i)].id == start_id) return i;
  }
  return 0;
}

Eigen::VectorXd VisitationProblem::Deadlines() const {
  Eigen::VectorXd r(size());
  for (int i = 0; i < size(); ++i) r(i) = objects[static_cast<std::size_t>(i)].deadline;
  return r;
}

Eigen::MatrixXd VisitationProblem::TravelTimes() const {
  std::vector<Point2> pts;
  pts.reserve(objects.size());
  for (const auto& o : objects) pts.push_back(o.position);
  return DistanceMatrix(pts) / speed;
}

double VisitationProblem::MinDeadline() const {
  double m = objects.empty() ? 1.0 : objects.front().deadline;
  for (const auto& o : objects) m = std::min(m, o.deadline);
  return m;
}

}  // namespace vigil::visitation
