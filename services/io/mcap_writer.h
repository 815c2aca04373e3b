#pragma once
/// \file
/// A byte-level writer of MCAP files (https://mcap.dev/spec, major version 0), written from the
/// specification: magic, Header, a data section of uncompressed Chunks (each holding the Schema,
/// Channel and Message records added since the previous one) each followed by one Message Index
/// per channel it holds, Data End (with the CRC-32 of everything before it), then a summary
/// section (Schemas, Channels, Statistics, Chunk Indexes, grouped by opcode), one Summary Offset
/// per group, the Footer (with the CRC-32 of the summary) and the magic again. All integers are
/// little-endian; CRCs are zlib's CRC-32.
///
/// The whole file is built in memory and returned by Finish(): the caller writes it atomically
/// (WriteFileAtomic), so an error never leaves half a file.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace vigil::io {

class McapWriter {
 public:
  /// `profile` and `library` go into the Header record. A chunk is closed once its records
  /// reach `chunk_bytes` (at least one message per chunk).
  McapWriter(const std::string& profile, const std::string& library,
             std::size_t chunk_bytes = 1 << 20);

  /// Registers a schema; returns its id (1, 2, ...). `encoding` is e.g. "protobuf" or
  /// "jsonschema"; `data` the schema itself (a serialized FileDescriptorSet, a JSON Schema).
  std::uint16_t AddSchema(const std::string& name, const std::string& encoding,
                          const std::string& data);
  /// Registers a channel on `schema_id` (from AddSchema); returns its id (1, 2, ...).
  std::uint16_t AddChannel(std::uint16_t schema_id, const std::string& topic,
                           const std::string& message_encoding,
                           const std::map<std::string, std::string>& metadata = {});
  /// Appends one message; times are nanoseconds (log_time indexes it). Throws std::logic_error
  /// for an unknown channel or after Finish().
  void AddMessage(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                  std::uint64_t publish_time, const std::string& data);

  /// Closes the last chunk, writes Data End, the summary and the footer; returns the file.
  std::string Finish();

  std::uint64_t messages() const { return message_count_; }
  std::size_t channels() const { return channels_.size(); }
  std::size_t schemas() const { return schemas_.size(); }

 private:
  struct IndexEntry {
    std::uint64_t log_time;
    std::uint64_t offset;  ///< in the chunk's uncompressed records
  };
  void CloseChunk();

  std::size_t chunk_bytes_;
  bool finished_ = false;
  std::string out_;                    ///< the file so far
  std::vector<std::string> schemas_;   ///< Schema records (index = id - 1)
  std::vector<std::string> channels_;  ///< Channel records (index = id - 1)
  std::string chunk_;                  ///< records of the open chunk
  std::map<std::uint16_t, std::vector<IndexEntry>> chunk_index_;  ///< open chunk, per channel
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;                 ///< its log-time range
  bool chunk_has_messages_ = false;
  std::vector<std::string> chunk_indexes_;  ///< Chunk Index records for the summary
  std::map<std::uint16_t, std::uint64_t> per_channel_;
  std::uint64_t message_count_ = 0, first_time_ = 0, last_time_ = 0;
};

}  // namespace vigil::io
