#pragma once
/// \file
/// A `.vrec` recording as an MCAP file (`vigil record export RUN.vrec --mcap RUN.mcap`), for
/// Foxglove and any other MCAP tool.
///
/// Channels:
/// - `/vigil/<Topic>` (Clock, AgentState, ...): one per topic of the recording, each message the
///   record's payload (vigil.pb.AgentStatePb, ...) Protobuf-encoded, its schema a
///   FileDescriptorSet taken from the recording's own header (the files defining the type and
///   their imports). Log time = the record's simulated time in ns; publish time = its wall
///   stamp (the log time when it has none); sequence = the record's seq.
/// - `/foxglove/scene` (foxglove.SceneUpdate, JSON): the map after every step that has agent
///   states; `/foxglove/events` (foxglove.Log, JSON): the mission events (foxglove_scene.h).

#include <cstdint>
#include <string>

#include "services/io/recording.h"

namespace vigil::io {

/// What an export wrote.
struct McapExportSummary {
  std::size_t schemas = 0;
  std::size_t channels = 0;
  std::uint64_t messages = 0;  ///< in all channels
  std::uint64_t records = 0;   ///< recording records written to the `/vigil/` channels
  std::uint64_t skipped = 0;   ///< records without a payload this build knows (not exported)
};

/// The MCAP file of `rec` (read from `source`, which errors name). Throws InputError when the
/// recording does not carry the schemas of its records (header.descriptors), when a topic
/// carries two payload types, or when the header's scenario does not parse. The caller writes
/// the bytes atomically (WriteFileAtomic): on any error nothing is left half-written.
std::string RecordingToMcap(const Recording& rec, const std::string& source,
                            McapExportSummary* summary = nullptr);

}  // namespace vigil::io
