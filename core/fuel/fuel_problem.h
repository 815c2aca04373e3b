#pragma once
/// \file
/// The model of seed §3.2.1: one vehicle with a fuel tank monitors n stationary objects (revisit
/// deadlines r_i, §3.1.1) and may refuel at q depots, each with its own price per unit of fuel.
///
/// Locations are numbered 0..n-1 (stationary objects, in scenario order) and n..n+q-1 (depots).
/// Travel is along straight lines at constant speed v (§3.1.1.2); fuel is consumed at the constant
/// rate f_c while flying, so the endurance is r_f = F / f_c (§3.2.1). Refuelling takes no time and
/// the vehicle chooses how much to buy (3.19).

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/common/field_error.h"
#include "core/common/geometry.h"

namespace vigil::fuel {

/// A stationary object of interest (a ground sensor): position and revisit deadline r_i > 0.
struct StationaryObject {
  std::uint32_t id = 0;
  std::string name;
  Point2 position = Point2::Zero();
  double deadline = 0.0;
};

/// A fuel depot with a constant positive price c_i per unit of fuel and unlimited stock (§3.2.1).
struct FuelDepot {
  std::uint32_t id = 0;
  std::string name;
  Point2 position = Point2::Zero();
  double price = 0.0;
};

/// The vehicle: speed v, tank capacity F and consumption rate f_c (fuel per unit time).
struct FuelVehicle {
  double speed = 1.0;
  double capacity = 0.0;
  double consumption_rate = 0.0;
  /// Fuel on board in the scenario (reported next to the f_0 the best path needs, 3.35).
  double initial_fuel = 0.0;
};

/// The options of fuel::Solve: bounds of the searches (scenario section `fuel`, or `vigil tours`
/// options).
struct SearchBounds {
  /// Stop the tour search after this many tours were found (0 = no limit); the result is "cut".
  std::uint64_t max_tours = 0;
  /// Longest tour (visits per period) the tour search builds (0 = no limit beyond the deadline
  /// of the start object, which already makes the search finite, Theorem 3.2.6).
  std::size_t max_tour_visits = 0;
  /// Longest general cyclic schedule (visits per period) searched; 0 = skip that search.
  std::size_t max_cycle_length = 0;
  /// Prune with the triangle-inequality look-ahead as well as the seed's continuity test
  /// (Algorithm 3.3). Both find the same tours; the look-ahead explores fewer partial tours.
  bool lookahead = true;
  /// How many tours (best first) the result keeps for reports and tests (0 = only the best).
  std::size_t keep_tours = 0;

  /// First invalid field under `fuel.` (max_cycle_length at most 64).
  Validation Validate() const;
};

/// A persistent visitation problem with fuel (seed §3.2).
struct FuelProblem {
  std::vector<StationaryObject> objects;  ///< scenario `stationary[]`
  std::vector<FuelDepot> depots;          ///< scenario `depots[]`
  FuelVehicle vehicle;                    ///< scenario `mobile[0]`

  /// First invalid field, named as in the scenario file: non-positive deadline, speed, capacity
  /// or consumption, negative price, no depot, two locations at the same position (the searches
  /// need positive travel times to end), a depot farther than the endurance from every object.
  Validation Validate() const;

  std::size_t n() const { return objects.size(); }
  std::size_t q() const { return depots.size(); }
  std::size_t LocationCount() const { return objects.size() + depots.size(); }
  bool IsDepot(int location) const { return static_cast<std::size_t>(location) >= objects.size(); }
  /// Endurance r_f = F / f_c (§3.2.1), a time.
  double Endurance() const { return vehicle.capacity / vehicle.consumption_rate; }
  Point2 Position(int location) const;
  /// Price of the depot at `location` (0 for stationary objects).
  double Price(int location) const;
  /// Revisit deadline of the object at `location`.
  double Deadline(int location) const {
    return objects[static_cast<std::size_t>(location)].deadline;
  }
  /// Scenario path of a location: `stationary[2]` or `depots[0]`.
  std::string FieldOf(int location) const;
  /// Short label for reports: the name, or S<id> / D<id>.
  std::string Label(int location) const;
  /// Travel times h(i, j) / v between all locations.
  Eigen::MatrixXd TravelTimes() const;
};

/// A proof of infeasibility simple enough to state in one line, if one exists: an object farther
/// than half the endurance from every depot (every fuel leg through it is longer than r_f, 3.26),
/// or a revisit deadline shorter than the round trip to the nearest other location (3.25). Empty
/// when no such simple reason applies (the search may still find no tour).
std::string SimpleInfeasibilityReason(const FuelProblem& problem);

}  // namespace vigil::fuel
