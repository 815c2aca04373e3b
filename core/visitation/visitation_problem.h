#pragma once
/// \file
/// The persistent visitation problem of seed §3.1.1-3.1.2: one agent at constant speed v visits n
/// stationary objects (positions (xi_i, zeta_i), revisit deadlines r_i) forever, so that the time
/// between consecutive visits of object i never exceeds r_i.
///
/// Objects are numbered by their position in the scenario's `stationary` list (index 0 is the
/// seed's object 1); ids are labels. Field paths in Validate() use the scenario file's names.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/common/field_error.h"
#include "core/common/geometry.h"

namespace vigil::visitation {

struct VisitObject {
  std::uint32_t id = 0;  ///< Scenario id (>= 1, unique).
  std::string name;      ///< Optional label for plots.
  Point2 position{0, 0};
  double deadline = 0;  ///< r_i > 0 (time units of the scenario).
};

struct VisitationProblem {
  std::vector<VisitObject> objects;
  double speed = 0;            ///< v > 0 (distance per time unit).
  std::uint32_t start_id = 0;  ///< Id of the start object; 0 = the first listed (seed: p(0)=1).

  /// First invalid field, named as in the scenario file: fewer than 2 objects, id 0 or duplicate,
  /// non-finite position, two objects at one position (travel time 0; the seed assumes isolated
  /// objects, §3.1.1.2), deadline not a finite number > 0, speed not > 0, unknown start id.
  Validation Validate() const;

  int size() const { return static_cast<int>(objects.size()); }
  /// Index of the start object (requires Validate() to pass).
  int StartIndex() const;
  /// r_i as a vector.
  Eigen::VectorXd Deadlines() const;
  /// T(i, j) = d_ij / v (3.8), the travel time of a step from i to j.
  Eigen::MatrixXd TravelTimes() const;
  /// Smallest revisit deadline: the time unit of the seed's dimensionless plots.
  double MinDeadline() const;
};

}  // namespace vigil::visitation
