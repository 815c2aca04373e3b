#include "core/marsupial/marsupial_problem.h"

#include <algorithm>
#include <cmath>

namespace vigil::marsupial {

namespace {

constexpr double kMaxStartDistance = 1e6;

bool Finite(const Point2& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }

std::string PrintPoint(const Point2& p) {
  return "(" + PrintNumber(p.x()) + ", " + PrintNumber(p.y()) + ")";
}

Validation Positive(const std::string& field, double v) {
  if (!(std::isfinite(v) && v > 0.0))
    return FieldError{field, "a finite number > 0", PrintNumber(v)};
  return std::nullopt;
}

Validation CheckAgent(const std::string& name, const AgentParams& a) {
  if (auto e = Positive(name + ".speed", a.speed)) return e;
  if (auto e = Positive(name + ".sensor_quality", a.sensor_quality)) return e;
  if (auto e = Positive(name + ".signature", a.signature)) return e;
  return std::nullopt;
}

}  // namespace

Validation MarsupialProblem::Validate() const {
  if (!Finite(carrier_start))
    return FieldError{"carrier_start", "finite coordinates", PrintPoint(carrier_start)};
  if (carrier_start.norm() == 0.0)
    return FieldError{"carrier_start",
                      "a point other than the origin (the object and sensor are there)",
                      PrintPoint(carrier_start)};
  // Distances enter squared and through logarithms: far beyond this the transcription's numbers
  // lose every digit and no start reaches a feasible point.
  if (!(carrier_start.norm() <= kMaxStartDistance))
    return FieldError{"carrier_start",
                      "a point within " + PrintNumber(kMaxStartDistance) + " of the origin",
                      PrintPoint(carrier_start)};
  if (auto e = CheckAgent("carrier", carrier)) return e;
  if (auto e = CheckAgent("passenger", passenger)) return e;
  if (auto e = Positive("reflectivity", reflectivity)) return e;
  if (auto e = Positive("sensor_constant", sensor_constant)) return e;
  if (auto e = Positive("information", information)) return e;
  // The information gathered is a log of distances divided by speed/quality: an exponent far
  // beyond double range means the mission cannot be represented.
  const double exponent =
      information *
      std::max(carrier.speed / carrier.sensor_quality, passenger.speed / passenger.sensor_quality) /
      reflectivity;
  if (!(exponent < 600.0))
    return FieldError{"information",
                      "information * speed / (reflectivity * sensor_quality) < 600 for both agents",
                      PrintNumber(exponent)};
  const Variant& v = variant;
  if (v.final_time) {
    if (auto e = Positive("variant.final_time", *v.final_time)) return e;
  }
  if (v.carrier_final && !Finite(*v.carrier_final))
    return FieldError{"variant.carrier_final", "finite coordinates", PrintPoint(*v.carrier_final)};
  if (v.passenger_final && !Finite(*v.passenger_final))
    return FieldError{"variant.passenger_final", "finite coordinates",
                      PrintPoint(*v.passenger_final)};
  const ReleaseLocus& l = v.release_locus;
  if (l.kind == ReleaseLocus::Kind::kCircle) {
    if (!Finite(l.center))
      return FieldError{"variant.release_locus.center", "finite coordinates", PrintPoint(l.center)};
    if (auto e = Positive("variant.release_locus.radius", l.radius)) return e;
  } else if (l.kind == ReleaseLocus::Kind::kLine) {
    if (!Finite(l.point))
      return FieldError{"variant.release_locus.point", "finite coordinates", PrintPoint(l.point)};
    if (!Finite(l.direction) || l.direction.norm() == 0.0)
      return FieldError{"variant.release_locus.direction", "a finite non-zero vector",
                        PrintPoint(l.direction)};
  }
  if (v.recovery && v.passenger_final)
    return FieldError{
        "variant.passenger_final",
        "no fixed passenger final position together with recovery (after recovery the "
        "passenger is on the carrier)",
        PrintPoint(*v.passenger_final)};
  return std::nullopt;
}

}  // namespace vigil::marsupial
