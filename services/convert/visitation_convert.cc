#include "services/convert/visitation_convert.h"

#include <cmath>
#include <filesystem>

#include "scenario.pb.h"
#include "services/io/input_error.h"
#include "services/io/json_message.h"

namespace vigil::convert {

VisitationScenario ToVisitationScenario(const pb::Scenario& scenario, const std::string& file) {
  VisitationScenario out;
  out.name =
      scenario.name().empty() ? std::filesystem::path(file).stem().string() : scenario.name();
  for (const auto& s : scenario.stationary()) {
    visitation::VisitObject o;
    o.id = s.id();
    o.name = s.name();
    o.position = Point2(s.position().x(), s.position().y());
    o.deadline = s.deadline();
    out.problem.objects.push_back(std::move(o));
  }
  if (scenario.mobile_size() < 1) {
    throw io::InputError(file, "mobile",
                         "expected one mobile agent (the visiting agent, mobile[0])");
  }
  out.problem.speed = scenario.mobile(0).speed();
  out.problem.start_id = scenario.mobile(0).start_stationary();
  if (auto e = out.problem.Validate()) throw io::InputError(file, *e);

  const auto& v = scenario.visitation();
  const std::string name = v.heuristic().empty() ? "mm2" : v.heuristic();
  auto h = visitation::ParseHeuristic(name);
  if (!h) {
    throw io::InputError(file, "visitation.heuristic",
                         "expected edf, mmK or msK with K = 1.." +
                             std::to_string(visitation::kMaxDepth) + ", got \"" + name + "\"");
  }
  out.heuristic = *h;
  if (!(std::isfinite(v.horizon()) && v.horizon() >= 0)) {
    throw io::InputError(
        file, "visitation.horizon",
        "expected a time >= 0 (0 = 20 x the largest deadline), got " + PrintNumber(v.horizon()));
  }
  out.horizon = v.horizon();
  if (!(std::isfinite(v.exact_time_limit()) && v.exact_time_limit() >= 0)) {
    throw io::InputError(
        file, "visitation.exact_time_limit",
        "expected seconds >= 0 (0 = no limit), got " + PrintNumber(v.exact_time_limit()));
  }
  out.exact_time_limit = v.exact_time_limit();
  return out;
}

VisitationScenario LoadVisitationScenario(const std::string& path) {
  pb::Scenario scenario;
  io::LoadJsonMessage(path, &scenario);
  return ToVisitationScenario(scenario, path);
}

}  // namespace vigil::convert
