#include "services/convert/marsupial_convert.h"

#include <algorithm>

#include "services/io/input_error.h"
#include "services/io/json_message.h"

namespace vigil::convert {

namespace {

using marsupial::ReleaseLocus;

Point2 ToPoint(const pb::Point& p) { return Point2(p.x(), p.y()); }

marsupial::AgentParams ToAgent(const pb::MarsupialAgent& a) {
  return {a.speed(), a.sensor_quality(), a.signature()};
}

}  // namespace

MarsupialInput FromProto(const pb::MarsupialScenario& msg, const std::string& source) {
  MarsupialInput in;
  auto require = [&](bool present, const std::string& field, const std::string& what) {
    if (!present) throw io::InputError(source, field, "expected " + what + " (missing)");
  };
  require(msg.has_carrier_start(), "carrier_start", "the carrier's initial position {x, y}");
  require(msg.has_carrier(), "carrier", "{speed, sensor_quality, signature}");
  require(msg.has_passenger(), "passenger", "{speed, sensor_quality, signature}");
  auto& p = in.problem;
  p.name = msg.name();
  p.carrier_start = ToPoint(msg.carrier_start());
  p.carrier = ToAgent(msg.carrier());
  p.passenger = ToAgent(msg.passenger());
  p.reflectivity = msg.reflectivity();
  p.sensor_constant = msg.sensor_constant();
  p.information = msg.information();
  if (msg.has_variant()) {
    const auto& v = msg.variant();
    if (v.has_final_time()) p.variant.final_time = v.final_time();
    if (v.has_carrier_final()) p.variant.carrier_final = ToPoint(v.carrier_final());
    if (v.has_passenger_final()) p.variant.passenger_final = ToPoint(v.passenger_final());
    p.variant.recovery = v.recovery();
    if (v.has_release_locus()) {
      const auto& l = v.release_locus();
      auto& out = p.variant.release_locus;
      if (l.kind() == "circle") {
        out.kind = ReleaseLocus::Kind::kCircle;
        require(l.has_center(), "variant.release_locus.center", "the circle's centre {x, y}");
        out.center = ToPoint(l.center());
        out.radius = l.radius();
      } else if (l.kind() == "line") {
        out.kind = ReleaseLocus::Kind::kLine;
        require(l.has_point(), "variant.release_locus.point", "a point {x, y} of the line");
        require(l.has_direction(), "variant.release_locus.direction",
                "the line's direction {x, y}");
        out.point = ToPoint(l.point());
        out.direction = ToPoint(l.direction());
      } else {
        throw io::InputError(source, "variant.release_locus.kind",
                             "expected \"circle\" or \"line\", got \"" + l.kind() + "\"");
      }
    }
  }
  if (auto e = p.Validate()) throw io::InputError(source, *e);

  auto& o = in.options;
  const auto& s = msg.solver();
  if (s.starts() != 0) o.starts = static_cast<int>(std::min<std::uint32_t>(s.starts(), 1000000));
  if (s.grid() != 0) o.grid = static_cast<int>(std::min<std::uint32_t>(s.grid(), 1000000));
  if (s.seed() != 0) o.seed = s.seed();
  if (s.global_evaluations() != 0)
    o.global_evaluations =
        static_cast<int>(std::min<std::uint32_t>(s.global_evaluations(), 100000000));
  if (s.global().empty() || s.global() == "none") {
    o.global = marsupial::GlobalStage::kNone;
  } else if (s.global() == "isres") {
    o.global = marsupial::GlobalStage::kIsres;
  } else {
    throw io::InputError(source, "solver.global",
                         "expected \"none\" or \"isres\", got \"" + s.global() + "\"");
  }
  if (auto e = o.Validate()) throw io::InputError(source, *e);
  return in;
}

MarsupialInput LoadMarsupialScenario(const std::string& path) {
  pb::MarsupialScenario msg;
  io::LoadJsonMessage(path, &msg);
  return FromProto(msg, path);
}

}  // namespace vigil::convert
