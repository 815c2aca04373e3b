#include "core/fuel/fuel_problem.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <string>

namespace vigil::fuel {

namespace {

bool Finite(const Point2& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }

FieldError Error(std::string field, std::string expected, double got) {
  return FieldError{std::move(field), std::move(expected), PrintNumber(got)};
}

}  // namespace

Point2 FuelProblem::Position(int location) const {
  const auto i = static_cast<std::size_t>(location);
  return i < objects.size() ? objects[i].position : depots[i - objects.size()].position;
}

double FuelProblem::Price(int location) const {
  return IsDepot(location) ? depots[static_cast<std::size_t>(location) - objects.size()].price
                           : 0.0;
}

std::string FuelProblem::FieldOf(int location) const {
  const auto i = static_cast<std::size_t>(location);
  return i < objects.size() ? FieldPath("stationary", i, "")
                            : FieldPath("depots", i - objects.size(), "");
}

std::string FuelProblem::Label(int location) const {
  const auto i = static_cast<std::size_t>(location);
  if (i < objects.size()) {
    return objects[i].name.empty() ? "S" + std::to_string(objects[i].id) : objects[i].name;
  }
  const auto& d = depots[i - objects.size()];
  return d.name.empty() ? "D" + std::to_string(d.id) : d.name;
}

Eigen::MatrixXd FuelProblem::TravelTimes() const {
  std::vector<Point2> points;
  points.reserve(LocationCount());
  for (std::size_t i = 0; i < LocationCount(); ++i) points.push_back(Position(static_cast<int>(i)));
  return DistanceMatrix(points) / vehicle.speed;
}

Validation FuelProblem::Validate() const {
  if (objects.empty()) return FieldError{"stationary", "at least one stationary object", "none"};
  for (std::size_t i = 0; i < objects.size(); ++i) {
    for (std::size_t k = 0; k < i; ++k) {
      if (objects[k].id == objects[i].id) {
        return FieldError{
            FieldPath("stationary", i, "id"), "an id not used by another stationary agent",
            std::to_string(objects[i].id) + " (also stationary[" + std::to_string(k) + "])"};
      }
    }
    if (!Finite(objects[i].position)) {
      return FieldError{FieldPath("stationary", i, "position"), "finite coordinates", "not finite"};
    }
    const double r = objects[i].deadline;
    if (!(r > 0.0) || !std::isfinite(r)) {
      return Error(FieldPath("stationary", i, "deadline"), "a revisit deadline > 0", r);
    }
  }
  if (depots.empty()) return FieldError{"depots", "at least one fuel depot (seed §3.2)", "none"};
  for (std::size_t k = 0; k < depots.size(); ++k) {
    if (!Finite(depots[k].position)) {
      return FieldError{FieldPath("depots", k, "position"), "finite coordinates", "not finite"};
    }
    const double c = depots[k].price;
    if (!(c >= 0.0) || !std::isfinite(c)) {
      return Error(FieldPath("depots", k, "price"), "a fuel price >= 0", c);
    }
  }
  const auto& v = vehicle;
  if (!(v.speed > 0.0) || !std::isfinite(v.speed)) {
    return Error("mobile[0].speed", "a speed > 0", v.speed);
  }
  if (!(v.capacity > 0.0) || !std::isfinite(v.capacity)) {
    return Error("mobile[0].fuel_capacity", "a tank capacity F > 0", v.capacity);
  }
  if (!(v.consumption_rate > 0.0) || !std::isfinite(v.consumption_rate)) {
    return Error("mobile[0].consumption_rate", "a consumption rate > 0 (fuel per unit time)",
                 v.consumption_rate);
  }
  if (!(v.initial_fuel >= 0.0) || !(v.initial_fuel <= v.capacity)) {
    return Error("mobile[0].initial_fuel",
                 "an initial fuel in [0, fuel_capacity = " + PrintNumber(v.capacity) + "]",
                 v.initial_fuel);
  }
  // Distinct positions: every step then takes a positive time and the searches end.
  for (std::size_t a = 0; a < LocationCount(); ++a) {
    for (std::size_t b = a + 1; b < LocationCount(); ++b) {
      const auto ia = static_cast<int>(a), ib = static_cast<int>(b);
      if (SamePlace(Position(ia), Position(ib))) {
        return FieldError{FieldOf(ib) + ".position", "a position distinct from " + FieldOf(ia),
                          "the same position"};
      }
    }
  }
  // A depot no object can be reached from on one tank is a typo, not a choice.
  const double reach = v.speed * Endurance();
  for (std::size_t k = 0; k < depots.size(); ++k) {
    double nearest = std::numeric_limits<double>::infinity();
    for (const auto& o : objects)
      nearest = std::min(nearest, (o.position - depots[k].position).norm());
    if (nearest > reach) {
      return FieldError{FieldPath("depots", k, "position"),
                        "a depot within the range v*F/f_c = " + PrintNumber(reach) +
                            " of at least one stationary object",
                        "nearest object at " + PrintNumber(nearest)};
    }
  }
  return std::nullopt;
}

Validation SearchBounds::Validate() const {
  if (max_cycle_length > 64) {
    return Error("fuel.max_cycle_length", "at most 64 visits per period",
                 static_cast<double>(max_cycle_length));
  }
  return std::nullopt;
}

std::string SimpleInfeasibilityReason(const FuelProblem& p) {
  const Eigen::MatrixXd t = p.TravelTimes();
  const double rf = p.Endurance();
  const auto n = static_cast<int>(p.n());
  const auto m = static_cast<int>(p.LocationCount());
  for (int i = 0; i < n; ++i) {
    double nearest_depot = std::numeric_limits<double>::infinity();
    double nearest_other = std::numeric_limits<double>::infinity();
    for (int j = 0; j < m; ++j) {
      if (j == i) continue;
      nearest_other = std::min(nearest_other, t(i, j));
      if (p.IsDepot(j)) nearest_depot = std::min(nearest_depot, t(i, j));
    }
    std::ostringstream s;
    if (2.0 * nearest_depot > rf) {
      s << p.FieldOf(i) << " (" << p.Label(i) << ") is " << nearest_depot * p.vehicle.speed
        << " from the nearest depot, farther than half the endurance range (v*F/f_c/2 = "
        << rf * p.vehicle.speed / 2 << "): no tank lasts from a depot to it and back";
      return s.str();
    }
    if (2.0 * nearest_other > p.Deadline(i)) {
      s << p.FieldOf(i) << " (" << p.Label(i) << ") has revisit deadline " << p.Deadline(i)
        << ", shorter than the round trip " << 2.0 * nearest_other
        << " to the nearest other location (the vehicle must leave it to refuel)";
      return s.str();
    }
  }
  return "";
}

}  // namespace vigil::fuel
