#pragma once
/// \file
/// Writing and reading `.vrec` recordings (layout in idl/proto/recording.proto).
///
/// The writer is the logger's RecordSink: records are buffered during a step and written with one
/// write(2) at the end of the step, so a killed logger leaves every completed step on disk. A
/// failed write (ENOSPC, EIO) cuts the file back to its last complete step and throws
/// RecordingWriteError naming the file. The reader accepts a file cut anywhere: it returns the
/// records before the cut and says where the torn tail starts.
///
/// Format 2 (magic `VIGILRC2`) frames every message as: payload length (u32, little-endian),
/// CRC-32 of those 4 bytes, the payload, CRC-32 of the payload (zlib's crc32). A damaged length is
/// caught by its own CRC, so a damaged file is never mistaken for a torn one. Format 1 (magic
/// `VIGILREC`, varint lengths, no checksums) is still read. Both check the header's scenario text
/// against its stored SHA-256.

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "recording.pb.h"
#include "services/io/input_error.h"
#include "sim/components/logger.h"
#include "sim/mission_spec.h"

namespace vigil::io {

/// SHA-256 of `data`, lower-case hex.
std::string Sha256Hex(const std::string& data);

/// Adds `f` to `set` after its imports (each file once): a set any Protobuf runtime can build.
void AddFileWithImports(const google::protobuf::FileDescriptor* f,
                        google::protobuf::FileDescriptorSet* set);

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
  std::uint64_t committed_ = 0;  ///< bytes on disk up to the end of the last complete step
  std::uint64_t steps_ = 0;      ///< complete steps on disk
  bool failed_ = false;          ///< a write failed: the file was cut back, nothing more is written
  std::uint64_t records_ = 0;
  bool finished_ = false;
};

/// A write to a recording failed (disk full, I/O error); the file keeps every complete step.
class RecordingWriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Where a recording is damaged (format 2 checksums or the header's SHA-256).
struct Damage {
  std::uint64_t offset = 0;       ///< byte offset of the first bad record
  std::uint64_t index = 0;        ///< its position among the records (0 = first after the header)
  std::uint64_t after_step = 0;   ///< step of the last good record before it
  std::string what;               ///< what failed ("payload checksum mismatch", ...)
  std::uint64_t bad_records = 0;  ///< damaged regions in all
  std::uint64_t good_after = 0;   ///< good records after the first bad one
};

struct Recording {
  pb::RecordingHeader header;
  std::vector<pb::Record> records;     ///< samples (the end record excluded)
  std::vector<std::uint64_t> offsets;  ///< byte offset of each of `records` in the file
  bool has_end = false;  ///< the run ended cleanly and the logger wrote its end record
  pb::RecordingEnd end;
  bool torn = false;          ///< the file ends inside a record
  std::uint64_t torn_at = 0;  ///< byte offset of the torn tail
  std::uint64_t bytes = 0;
  std::uint32_t format = 2;      ///< framing read: 1 (no checksums) or 2
  std::optional<Damage> damage;  ///< set when a check failed (only with Salvage)
  bool header_sha_ok = true;     ///< the scenario text matches scenario_sha256
};

/// How readers treat a damaged file.
enum class ReadMode {
  kStrict,   ///< a damaged record or header throws DamagedRecording
  kSalvage,  ///< damaged records are skipped; Recording::damage says where they were
};

/// A recording that fails its checksums (an InputError: the file, the offset, the step).
class DamagedRecording : public InputError {
 public:
  DamagedRecording(const std::string& path, const Damage& d);
  const Damage& damage() const { return damage_; }

 private:
  Damage damage_;
};

/// Reads a recording. Throws InputError(path, ...) when the file is not a recording (magic or
/// header unreadable) and, in kStrict mode, DamagedRecording when a checksum or the header's
/// SHA-256 fails; a torn tail is not an error (see Recording::torn).
Recording ReadRecording(const std::string& path, ReadMode mode = ReadMode::kStrict);
/// The same from bytes already in memory; `path` names them in errors.
Recording ParseRecording(const std::string& data, const std::string& path,
                         ReadMode mode = ReadMode::kStrict);

}  // namespace vigil::io
