#pragma once
/// \file
/// Writing and reading `.vrec` recordings (layout in idl/proto/recording.proto).
///
/// The writer is the logger's RecordSink: records are buffered during a step and written with one
/// write(2) at the end of the step, so a killed logger leaves every completed step on disk. The
/// reader accepts a file cut anywhere: it returns the records before the cut and says where the
/// torn tail starts.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "recording.pb.h"
#include "sim/components/logger.h"
#include "sim/mission_spec.h"

namespace vigil::io {

/// SHA-256 of `data`, lower-case hex.
std::string Sha256Hex(const std::string& data);

/// A header for a run of `spec` (descriptors, revision, wall clock filled in).
pb::RecordingHeader MakeRecordingHeader(const sim::MissionSpec& spec,
                                        const std::string& scenario_json,
                                        const std::string& transport,
                                        const std::vector<std::string>& participants,
                                        const std::string& build_revision);

class RecordingWriter : public sim::RecordSink {
 public:
  /// Creates (truncates) `path` and writes the header; throws std::runtime_error naming the path.
  RecordingWriter(const std::string& path, const pb::RecordingHeader& header);
  /// Reopens the recording a killed logger left, to go on with it (a respawned logger): cuts it
  /// after its last complete step and returns a writer appending there; `*first_missing` = the
  /// first step whose samples are not on disk. Throws when the file is not a recording or the
  /// run already ended in it.
  static std::unique_ptr<RecordingWriter> Resume(const std::string& path,
                                                 std::uint64_t* first_missing);
  ~RecordingWriter() override;
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  void Write(const sim::Envelope& e) override;
  void EndStep(std::uint64_t step) override;
  void Finish(std::uint64_t steps, const std::string& reason) override;
  std::uint64_t records() const { return records_; }
  bool finished() const { return finished_; }

 private:
  RecordingWriter() = default;
  void Append(const google::protobuf::Message& m);
  void FlushBuffer();
  std::string path_;
  int fd_ = -1;
  std::string buffer_;
  std::uint64_t records_ = 0;
  bool finished_ = false;
};

struct Recording {
  pb::RecordingHeader header;
  std::vector<pb::Record> records;  ///< samples (the end record excluded)
  std::vector<std::uint64_t> offsets;  ///< byte offset of each of `records` in the file
  bool has_end = false;             ///< the run ended cleanly and the logger wrote its end record
  pb::RecordingEnd end;
  bool torn = false;          ///< the file ends inside a record
  std::uint64_t torn_at = 0;  ///< byte offset of the torn tail
  std::uint64_t bytes = 0;
};

/// Reads a recording. Throws InputError(path, ...) when the file is not a recording (magic or
/// header unreadable); a torn tail is not an error (see Recording::torn).
Recording ReadRecording(const std::string& path);
/// The same from bytes already in memory; `path` names them in errors.
Recording ParseRecording(const std::string& data, const std::string& path);

}  // namespace vigil::io
