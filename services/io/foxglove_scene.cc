#include "services/io/foxglove_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include <nlohmann/json.hpp>

#include "sim/msg/mission.h"

namespace vigil::io {

namespace {
using nlohmann::json;

// --- JSON Schema building blocks (draft 2020-12 keywords only) ---
json Num() { return {{"type", "number"}}; }
json Int() { return {{"type", "integer"}}; }
json Str() { return {{"type", "string"}}; }
json Bool() { return {{"type", "boolean"}}; }
json Obj(const std::string& title, json properties) {
  return {{"type", "object"}, {"title", title}, {"properties", std::move(properties)}};
}
json Arr(json items) { return {{"type", "array"}, {"items", std::move(items)}}; }

json TimeSchema(const std::string& title) { return Obj(title, {{"sec", Int()}, {"nsec", Int()}}); }
json Vec3Schema(const std::string& title) {
  return Obj(title, {{"x", Num()}, {"y", Num()}, {"z", Num()}});
}
json PoseSchema() {
  return Obj("foxglove.Pose",
             {{"position", Vec3Schema("foxglove.Vector3")},
              {"orientation", Obj("foxglove.Quaternion",
                                  {{"x", Num()}, {"y", Num()}, {"z", Num()}, {"w", Num()}})}});
}
json ColorSchema() {
  return Obj("foxglove.Color", {{"r", Num()}, {"g", Num()}, {"b", Num()}, {"a", Num()}});
}
json ShapeSchema(const std::string& title) {  // cube and sphere: pose, size, color
  return Obj(
      title,
      {{"pose", PoseSchema()}, {"size", Vec3Schema("foxglove.Vector3")}, {"color", ColorSchema()}});
}

json EntitySchema() {
  json cylinder = ShapeSchema("foxglove.CylinderPrimitive");
  cylinder["properties"]["bottom_scale"] = Num();
  cylinder["properties"]["top_scale"] = Num();
  const json line =
      Obj("foxglove.LinePrimitive", {{"type",
                                      {{"type", "integer"},
                                       {"enum", {0, 1, 2}},
                                       {"description", "0 LINE_STRIP, 1 LINE_LOOP, 2 LINE_LIST"}}},
                                     {"pose", PoseSchema()},
                                     {"thickness", Num()},
                                     {"scale_invariant", Bool()},
                                     {"points", Arr(Vec3Schema("foxglove.Point3"))},
                                     {"color", ColorSchema()},
                                     {"colors", Arr(ColorSchema())},
                                     {"indices", Arr(Int())}});
  const json text = Obj("foxglove.TextPrimitive", {{"pose", PoseSchema()},
                                                   {"billboard", Bool()},
                                                   {"font_size", Num()},
                                                   {"scale_invariant", Bool()},
                                                   {"color", ColorSchema()},
                                                   {"text", Str()}});
  // Arrows, triangles and models are never written by vigil: their lists are always empty.
  const json unused = Arr({{"type", "object"}});
  return Obj("foxglove.SceneEntity",
             {{"timestamp", TimeSchema("time")},
              {"frame_id", Str()},
              {"id", Str()},
              {"lifetime", TimeSchema("duration")},
              {"frame_locked", Bool()},
              {"metadata", Arr(Obj("foxglove.KeyValuePair", {{"key", Str()}, {"value", Str()}}))},
              {"arrows", unused},
              {"cubes", Arr(ShapeSchema("foxglove.CubePrimitive"))},
              {"spheres", Arr(ShapeSchema("foxglove.SpherePrimitive"))},
              {"cylinders", Arr(cylinder)},
              {"lines", Arr(line)},
              {"triangles", unused},
              {"texts", Arr(text)},
              {"models", unused}});
}

// --- messages ---
constexpr char kFrame[] = "map";

json Time(std::uint64_t ns) { return {{"sec", ns / 1000000000u}, {"nsec", ns % 1000000000u}}; }
json Pose(double x, double y, double z = 0) {
  return {{"position", {{"x", x}, {"y", y}, {"z", z}}},
          {"orientation", {{"x", 0}, {"y", 0}, {"z", 0}, {"w", 1}}}};
}
json Color(double r, double g, double b, double a = 1) {
  return {{"r", r}, {"g", g}, {"b", b}, {"a", a}};
}
json Shape(double x, double y, double z, double size, const json& color) {
  return {
      {"pose", Pose(x, y, z)}, {"size", {{"x", size}, {"y", size}, {"z", size}}}, {"color", color}};
}
json Label(double x, double y, double z, const std::string& text) {
  return {{"pose", Pose(x, y, z)},   {"billboard", true},       {"font_size", 14.0},
          {"scale_invariant", true}, {"color", Color(1, 1, 1)}, {"text", text}};
}

json Entity(std::uint64_t ns, const std::string& id) {
  json e = {{"timestamp", Time(ns)},
            {"frame_id", kFrame},
            {"id", id},
            {"lifetime", {{"sec", 0}, {"nsec", 0}}},
            {"frame_locked", false},
            {"metadata", json::array()}};
  for (const char* k :
       {"arrows", "cubes", "spheres", "cylinders", "lines", "triangles", "texts", "models"})
    e[k] = json::array();
  return e;
}

/// A number for a label: 4 significant digits ("12.5", not "12.500000").
std::string Short(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string EventText(const pb::MissionEventPb& e) {
  std::string s = e.kind() <= static_cast<unsigned>(sim::kLastEventKind)
                      ? sim::EventKindName(static_cast<sim::EventKind>(e.kind()))
                      : "event " + std::to_string(e.kind());
  s += ": agent " + std::to_string(e.agent());
  if (e.node() >= 0) s += ", node " + std::to_string(e.node());
  if (e.value() != 0) s += ", value " + Short(e.value());
  if (e.slack() != 0) s += ", slack " + Short(e.slack());
  if (!e.text().empty()) s += " (" + e.text() + ")";
  return s;
}
}  // namespace

FoxgloveScene::FoxgloveScene(const pb::Scenario& scenario) : scenario_(scenario) {
  double lo_x = std::numeric_limits<double>::max(), hi_x = -lo_x, lo_y = lo_x, hi_y = -lo_x;
  auto extend = [&](const pb::Point& p) {
    lo_x = std::min(lo_x, p.x()), hi_x = std::max(hi_x, p.x());
    lo_y = std::min(lo_y, p.y()), hi_y = std::max(hi_y, p.y());
  };
  for (const auto& s : scenario_.stationary()) extend(s.position());
  for (const auto& d : scenario_.depots()) extend(d.position());
  const double extent = std::max(hi_x - lo_x, hi_y - lo_y);
  if (std::isfinite(extent) && extent > 0) size_ = extent / 40;
}

const std::string& FoxgloveScene::SceneUpdateSchema() {
  static const std::string s = [] {
    json deletion = Obj(
        "foxglove.SceneEntityDeletion",
        {{"timestamp", TimeSchema("time")},
         {"type", {{"type", "integer"}, {"enum", {0, 1}}, {"description", "0 MATCHING_ID, 1 ALL"}}},
         {"id", Str()}});
    json schema = Obj("foxglove.SceneUpdate",
                      {{"deletions", Arr(deletion)}, {"entities", Arr(EntitySchema())}});
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema";
    return schema.dump();
  }();
  return s;
}

const std::string& FoxgloveScene::LogSchema() {
  static const std::string s = [] {
    json schema =
        Obj("foxglove.Log",
            {{"timestamp", TimeSchema("time")},
             {"level",
              {{"type", "integer"},
               {"enum", {0, 1, 2, 3, 4, 5}},
               {"description", "0 UNKNOWN, 1 DEBUG, 2 INFO, 3 WARNING, 4 ERROR, 5 FATAL"}}},
             {"message", Str()},
             {"name", Str()},
             {"file", Str()},
             {"line", Int()}});
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema";
    return schema.dump();
  }();
  return s;
}

void FoxgloveScene::Update(const pb::AgentStatePb& agent) { agents_[agent.agent()] = agent; }
void FoxgloveScene::Update(const pb::WorldStatePb& world) { world_ = world; }

std::string FoxgloveScene::SceneUpdateJson(std::uint64_t time_ns) const {
  json entities = json::array();
  // Node positions by id as roads name them: stationary-agent ids, 0 = the base.
  std::map<std::uint32_t, pb::Point> nodes;
  for (const auto& s : scenario_.stationary()) nodes[s.id()] = s.position();
  for (const auto& d : scenario_.depots())
    if (d.is_base()) nodes[0] = d.position();
  if (scenario_.roads_size() > 0) {
    json roads = Entity(time_ns, "roads");
    json line = {{"type", 2},
                 {"pose", Pose(0, 0)},
                 {"thickness", 2.0},
                 {"scale_invariant", true},
                 {"points", json::array()},
                 {"color", Color(0.6, 0.6, 0.6)},
                 {"colors", json::array()},
                 {"indices", json::array()}};
    for (const auto& r : scenario_.roads()) {
      if (!nodes.count(r.from()) || !nodes.count(r.to())) continue;
      for (const auto& p : {nodes[r.from()], nodes[r.to()]})
        line["points"].push_back({{"x", p.x()}, {"y", p.y()}, {"z", 0}});
    }
    roads["lines"].push_back(line);
    entities.push_back(roads);
  }
  for (int i = 0; i < scenario_.stationary_size(); ++i) {
    const auto& s = scenario_.stationary(i);
    json e = Entity(time_ns, "stationary/" + std::to_string(s.id()));
    json color = Color(0.5, 0.5, 0.5);  // a junction, or no slack recorded yet
    std::string label = s.name().empty() ? "S" + std::to_string(s.id()) : s.name();
    if (!s.junction() && s.deadline() > 0 && i < world_.slack_size()) {
      const double slack = world_.slack(i);
      const double f = std::clamp(slack / s.deadline(), 0.0, 1.0);
      color = slack < 0 ? Color(0.3, 0, 0) : Color(1 - f, f, 0);  // green -> red; dark: missed
      label += slack < 0 ? " MISSED" : " slack " + Short(slack);
    }
    e["cubes"].push_back(Shape(s.position().x(), s.position().y(), 0, size_, color));
    e["texts"].push_back(Label(s.position().x(), s.position().y(), size_, label));
    e["metadata"].push_back({{"key", "deadline"}, {"value", Short(s.deadline())}});
    entities.push_back(e);
  }
  for (const auto& d : scenario_.depots()) {
    json e = Entity(time_ns, (d.is_base() ? "base/" : "depot/") + std::to_string(d.id()));
    json c = Shape(d.position().x(), d.position().y(), 0, size_ * 1.5,
                   d.is_base() ? Color(0.2, 0.4, 1) : Color(0.2, 0.8, 1));
    c["bottom_scale"] = 1.0, c["top_scale"] = 1.0;
    e["cylinders"].push_back(c);
    const std::string name = d.name().empty() ? (d.is_base() ? "base" : "depot") : d.name();
    e["texts"].push_back(
        Label(d.position().x(), d.position().y(), size_ * 1.5, name + " @" + Short(d.price())));
    entities.push_back(e);
  }
  for (const auto& [id, a] : agents_) {
    json e = Entity(time_ns, "agent/" + std::to_string(id));
    e["spheres"].push_back(Shape(a.x(), a.y(), size_, size_,
                                 a.out_of_fuel() ? Color(0.4, 0.4, 0.4) : Color(1, 0.6, 0)));
    std::string label = "agent " + std::to_string(id);
    if (a.destination() >= 0) label += " -> " + std::to_string(a.destination());
    label += " fuel " + Short(a.fuel());
    e["texts"].push_back(Label(a.x(), a.y(), size_ * 2, label));
    entities.push_back(e);
  }
  return json{{"deletions", json::array()}, {"entities", entities}}.dump();
}

std::string FoxgloveScene::LogJson(const pb::MissionEventPb& event, const std::string& source,
                                   std::uint64_t time_ns) const {
  const bool warn = event.kind() == 2 || event.kind() == 3 || event.kind() == 5;
  return json{{"timestamp", Time(time_ns)},
              {"level", warn ? 3 : 2},
              {"message", EventText(event)},
              {"name", source},
              {"file", ""},
              {"line", 0}}
      .dump();
}

}  // namespace vigil::io
