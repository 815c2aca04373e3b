#include "services/io/mcap_export.h"

#include <cmath>
#include <map>
#include <memory>

#include <google/protobuf/descriptor.h>
#include <google/protobuf/descriptor.pb.h>

#include "scenario.pb.h"
#include "services/io/foxglove_scene.h"
#include "services/io/input_error.h"
#include "services/io/json_message.h"
#include "services/io/mcap_writer.h"
#include "sim/msg/clock.h"

namespace vigil::io {

namespace {
namespace gp = google::protobuf;

std::string TopicChannel(std::uint32_t topic) {
  if (topic < static_cast<std::uint32_t>(sim::kTopicCount))
    return std::string("/vigil/") + sim::TopicName(static_cast<sim::Topic>(topic));
  return "/vigil/topic" + std::to_string(topic);
}

/// The record's payload field (nullptr when it holds none this build knows).
const gp::FieldDescriptor* Payload(const pb::Record& r) {
  static const gp::OneofDescriptor* oneof = pb::Record::descriptor()->FindOneofByName("payload");
  return r.GetReflection()->GetOneofFieldDescriptor(r, oneof);
}

/// The recording's schemas as a pool; each message type's schema as a FileDescriptorSet.
class Schemas {
 public:
  Schemas(const pb::RecordingHeader& header, const std::string& source) : source_(source) {
    if (header.descriptors().file_size() == 0)
      throw InputError(source, "header.descriptors",
                       "expected the FileDescriptorSet of the recorded messages (an MCAP file "
                       "needs their schemas), got none");
    for (const auto& f : header.descriptors().file())
      if (pool_.BuildFile(f) == nullptr)
        throw InputError(source, "header.descriptors",
                         "expected a FileDescriptorSet whose files build in order, got '" +
                             f.name() + "' that does not (an import missing or out of order?)");
  }
  /// Serialized FileDescriptorSet of `type`'s file and its imports.
  std::string SetFor(const std::string& type, std::uint32_t topic) const {
    const gp::Descriptor* d = pool_.FindMessageTypeByName(type);
    if (d == nullptr)
      throw InputError(source_, "header.descriptors",
                       "expected the schema of " + type + " (topic " + std::to_string(topic) +
                           " carries it), got a set without it");
    gp::FileDescriptorSet set;
    AddFileWithImports(d->file(), &set);
    return set.SerializeAsString();
  }

 private:
  std::string source_;
  gp::DescriptorPool pool_;
};

std::uint64_t SimNanos(const pb::Record& r, std::size_t index, const std::string& source) {
  const double ns = r.time() * 1e9;
  if (!std::isfinite(ns) || ns < 0 || ns >= 1.8e19)
    throw InputError(source, "records[" + std::to_string(index) + "].time",
                     "expected a simulated time >= 0 that fits in uint64 nanoseconds, got " +
                         std::to_string(r.time()));
  return static_cast<std::uint64_t>(std::llround(ns));
}
}  // namespace

std::string RecordingToMcap(const Recording& rec, const std::string& source,
                            McapExportSummary* summary) {
  const Schemas schemas(rec.header, source);
  pb::Scenario scenario;
  ParseJsonMessage(rec.header.scenario_json(), source + " (header.scenario_json)", &scenario);
  FoxgloveScene scene(scenario);

  McapWriter w("", "vigil " + rec.header.build_revision());
  McapExportSummary s;
  struct Channel {
    std::uint16_t id;
    const gp::FieldDescriptor* payload;
  };
  std::map<std::uint32_t, Channel> topics;
  const auto scene_schema =
      w.AddSchema("foxglove.SceneUpdate", "jsonschema", FoxgloveScene::SceneUpdateSchema());
  const auto scene_channel = w.AddChannel(scene_schema, "/foxglove/scene", "json");
  const auto log_schema = w.AddSchema("foxglove.Log", "jsonschema", FoxgloveScene::LogSchema());
  const auto log_channel = w.AddChannel(log_schema, "/foxglove/events", "json");
  std::uint32_t scene_seq = 0, log_seq = 0;

  for (std::size_t i = 0; i < rec.records.size(); ++i) {
    const pb::Record& r = rec.records[i];
    const gp::FieldDescriptor* field = Payload(r);
    if (field == nullptr || field->message_type() == nullptr) {
      ++s.skipped;
      continue;
    }
    auto it = topics.find(r.topic());
    if (it == topics.end()) {
      const std::string type = field->message_type()->full_name();
      const auto schema = w.AddSchema(type, "protobuf", schemas.SetFor(type, r.topic()));
      const auto channel = w.AddChannel(schema, TopicChannel(r.topic()), "protobuf",
                                        {{"vigil.topic", std::to_string(r.topic())}});
      it = topics.emplace(r.topic(), Channel{channel, field}).first;
    } else if (it->second.payload != field) {
      throw InputError(source, "records[" + std::to_string(i) + "]",
                       "expected topic " + std::to_string(r.topic()) + " to carry " +
                           it->second.payload->message_type()->full_name() + " only, got " +
                           field->message_type()->full_name());
    }
    const std::uint64_t log_time = SimNanos(r, i, source);
    const std::uint64_t publish =
        r.wall_ns() > 0 ? static_cast<std::uint64_t>(r.wall_ns()) : log_time;
    const gp::Message& payload = r.GetReflection()->GetMessage(r, field);
    w.AddMessage(it->second.id, static_cast<std::uint32_t>(r.seq()), log_time, publish,
                 payload.SerializeAsString());
    ++s.records;

    if (r.has_agent_state()) scene.Update(r.agent_state());
    if (r.has_world_state()) scene.Update(r.world_state());
    if (r.has_mission_event())
      w.AddMessage(log_channel, log_seq++, log_time, publish,
                   scene.LogJson(r.mission_event(), r.source(), log_time));
    const bool last_of_step = i + 1 == rec.records.size() || rec.records[i + 1].step() != r.step();
    if (last_of_step && scene.has_agents())
      w.AddMessage(scene_channel, scene_seq++, log_time, log_time, scene.SceneUpdateJson(log_time));
  }
  s.schemas = w.schemas();
  s.channels = w.channels();
  s.messages = w.messages();
  std::string out = w.Finish();
  if (summary != nullptr) *summary = s;
  return out;
}

}  // namespace vigil::io
