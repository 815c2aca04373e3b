#pragma once
/// \file
/// The marsupial problem of seed §5.2 with the variants of §5.1 as options.
///
/// A carrier starts at x_c0 (5.68) and carries a passenger, which it may release at time alpha at
/// its own position (5.69). Both move at constant speed with the heading as control (5.70)-(5.71).
/// Each agent gathers information about an object at the origin at rate k w / r (5.74); the
/// mission ends at t_f when the information reaches I_f (5.75), starting from 0 (5.76). The cost is
/// the signal returned to the opponent's sensor (colocated with the object): the integral of
/// gamma s / r per deployed agent (5.77)-(5.79). The passenger may also never be released
/// (alpha = t_f). Before release (and after recovery) the passenger is on board and neither
/// senses nor is seen.

#include <optional>
#include <string>

#include "core/common/field_error.h"
#include "core/common/geometry.h"

namespace vigil::marsupial {

/// Constant parameters of one agent.
struct AgentParams {
  double speed = 1.0;           ///< v_c or v_p > 0 (5.70)-(5.71)
  double sensor_quality = 1.0;  ///< w_c or w_p > 0 (5.74)
  double signature = 1.0;       ///< s_c or s_p > 0 (5.77)-(5.78)
};

/// A locus l(x_c, alpha) = 0 on which the release must happen (§5.1.5.3, 5.39-5.42).
struct ReleaseLocus {
  enum class Kind { kNone, kCircle, kLine };
  Kind kind = Kind::kNone;
  Point2 center = Point2::Zero();  ///< kCircle: |x - center| = radius
  double radius = 0.0;
  Point2 point = Point2::Zero();  ///< kLine: through `point` along `direction`
  Point2 direction = Point2(1.0, 0.0);
};

/// Variants of §5.1 layered on the §5.2 problem.
struct Variant {
  /// Fixed final time (§5.1.5.1): the information I_f is reached exactly at t_f = final_time.
  std::optional<double> final_time;
  /// Fixed final positions (5.4)-(5.5), each optional.
  std::optional<Point2> carrier_final;
  std::optional<Point2> passenger_final;
  /// Release on a locus (§5.1.5.3). With a locus the release is required to happen on it.
  ReleaseLocus release_locus;
  /// Recovery at time beta (§5.1.5.4): the passenger must be back at the carrier (5.43); after
  /// beta it rides on the carrier again (so its velocity is the carrier's, 5.44) and stops sensing
  /// (5.45 uses L^c on [beta, t_f]).
  bool recovery = false;

  /// True when no option is set: the plain §5.2 problem, for which (5.87)-(5.90) and
  /// Theorem 5.2.3 are derived.
  bool IsPlain() const {
    return !final_time && !carrier_final && !passenger_final &&
           release_locus.kind == ReleaseLocus::Kind::kNone && !recovery;
  }
};

struct MarsupialProblem {
  std::string name;
  Point2 carrier_start{-5.0, 20.0};  ///< (x_c0, y_c0), must not be the origin
  AgentParams carrier, passenger;
  double reflectivity = 1.0;     ///< k > 0
  double sensor_constant = 1.0;  ///< gamma > 0
  double information = 0.35;     ///< I_f > 0
  Variant variant;

  /// Checks every field; field paths are those of idl/proto/marsupial.proto.
  Validation Validate() const;

  /// gamma s / (k w) of an agent: signal returned per unit of information gathered. Because both
  /// integrands of (5.74) and (5.79) are proportional to 1/r, J = rho_c I_c + rho_p I_p exactly,
  /// where I_c, I_p are the information each agent gathered (I_c + I_p = I_f).
  double CostPerInformation(const AgentParams& a) const {
    return sensor_constant * a.signature / (reflectivity * a.sensor_quality);
  }
};

}  // namespace vigil::marsupial
