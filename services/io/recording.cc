#include "services/io/recording.h"

#include <fcntl.h>
#include <openssl/sha.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <limits>
#include <set>
#include <stdexcept>
#include <string_view>

#include <google/protobuf/descriptor.pb.h>
#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>

#include "scenario.pb.h"
#include "services/io/crc32.h"
#include "services/io/input_error.h"
#include "services/io/json_message.h"
#include "services/io/record_codec.h"
#include "sim/envelope.h"

namespace vigil::io {

namespace {
constexpr char kMagicV1[] = "VIGILREC";  // format 1: varint lengths, no checksums
constexpr char kMagic[] = "VIGILRC2";    // format 2: checksummed frames (recording.h)
constexpr std::size_t kMagicSize = 8;
constexpr std::uint32_t kFormatVersion = 2;
constexpr std::size_t kFrameHead = 8;    // length + its CRC
constexpr std::size_t kFrameExtra = 12;  // head + payload CRC

void PutU32(std::string* s, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) s->push_back(static_cast<char>((v >> (8 * k)) & 0xffu));
}

std::uint32_t GetU32(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  for (int k = 3; k >= 0; --k)
    v = (v << 8) | static_cast<unsigned char>(s[at + static_cast<std::size_t>(k)]);
  return v;
}

enum class Frame { kOk, kEof, kTorn, kBadLength, kBadPayload };

/// Reads the format-2 frame at `pos`: its payload and where the next frame starts. A frame that
/// runs past the end of the file is torn only when its length passed its own checksum.
Frame ReadFrame(const std::string& d, std::size_t pos, std::string_view* payload,
                std::size_t* next) {
  if (pos == d.size()) return Frame::kEof;
  if (d.size() - pos < kFrameHead) return Frame::kTorn;
  const std::uint32_t len = GetU32(d, pos);
  if (Crc32(d.data() + pos, 4) != GetU32(d, pos + 4)) return Frame::kBadLength;
  if (d.size() - pos - kFrameHead < static_cast<std::size_t>(len) + 4) return Frame::kTorn;
  *payload = std::string_view(d).substr(pos + kFrameHead, len);
  *next = pos + kFrameExtra + len;
  if (Crc32(payload->data(), len) != GetU32(d, pos + kFrameHead + len)) return Frame::kBadPayload;
  return Frame::kOk;
}

/// The first offset after `from` where a whole, checksummed frame starts (d.size() if none).
std::size_t Resync(const std::string& d, std::size_t from) {
  std::string_view payload;
  std::size_t next = 0;
  for (std::size_t p = from; p + kFrameExtra <= d.size(); ++p) {
    // Most offsets hold a "length" longer than the rest of the file: skip those unchecksummed.
    if (GetU32(d, p) > d.size() - p - kFrameExtra) continue;
    if (ReadFrame(d, p, &payload, &next) == Frame::kOk) return p;
  }
  return d.size();
}

std::string DamageText(const Damage& d) {
  std::string s = d.index == 0 && d.what.rfind("header", 0) == 0
                      ? d.what
                      : "record " + std::to_string(d.index) + " at byte " +
                            std::to_string(d.offset) + " (after step " +
                            std::to_string(d.after_step) + "): " + d.what;
  s += "; " + std::to_string(d.good_after) + " good records follow";
  return s + " (`vigil record verify` for details; --salvage reads the records that check)";
}

}  // namespace

void AddFileWithImports(const google::protobuf::FileDescriptor* f,
                        google::protobuf::FileDescriptorSet* set) {
  for (const auto& existing : set->file())
    if (existing.name() == f->name()) return;
  for (int i = 0; i < f->dependency_count(); ++i) AddFileWithImports(f->dependency(i), set);
  f->CopyTo(set->add_file());
}

std::string Sha256Hex(const std::string& data) {
  unsigned char digest[SHA256_DIGEST_LENGTH];
  SHA256(reinterpret_cast<const unsigned char*>(data.data()), data.size(), digest);
  static const char* hex = "0123456789abcdef";
  std::string s;
  for (unsigned char c : digest) s += hex[c >> 4], s += hex[c & 15];
  return s;
}

pb::RecordingHeader MakeRecordingHeader(const sim::MissionSpec& spec,
                                        const std::string& scenario_json,
                                        const std::string& transport,
                                        const std::vector<std::string>& participants,
                                        const std::string& build_revision) {
  pb::RecordingHeader h;
  h.set_format_version(kFormatVersion);
  h.set_scenario_name(spec.name);
  h.set_scenario_json(scenario_json);
  h.set_scenario_sha256(Sha256Hex(scenario_json));
  h.set_seed(spec.seed);
  h.set_variant(sim::VariantName(spec.runtime.variant));
  h.set_mission(spec.runtime.mission);
  h.set_build_revision(build_revision);
  h.set_transport(transport);
  for (const auto& p : participants) h.add_participants(p);
  h.set_step(spec.runtime.step);
  h.set_start_wall_ns(sim::WallNanos());
  AddFileWithImports(pb::Record::descriptor()->file(), h.mutable_descriptors());
  AddFileWithImports(pb::Scenario::descriptor()->file(), h.mutable_descriptors());
  return h;
}

DamagedRecording::DamagedRecording(const std::string& path, const Damage& d)
    : InputError(path, "", "damaged recording: " + DamageText(d)), damage_(d) {}

RecordingWriter::RecordingWriter(const std::string& path, const pb::RecordingHeader& header)
    : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw RecordingWriteError(path + ": cannot create recording: " + std::strerror(errno));
  buffer_.assign(kMagic, kMagicSize);
  Append(header);
  try {
    FlushBuffer();
  } catch (const RecordingWriteError&) {
    ::close(fd_);
    fd_ = -1;
    ::unlink(path.c_str());  // not even a header: leave nothing under the final name
    throw;
  }
}

std::unique_ptr<RecordingWriter> RecordingWriter::Resume(const std::string& path,
                                                         std::uint64_t* first_missing) {
  const Recording rec = ReadRecording(path);
  if (rec.has_end)
    throw std::runtime_error(path + ": the run recorded in it has ended; nothing to resume");
  if (rec.format != 2)
    throw std::runtime_error(path + ": a format-" + std::to_string(rec.format) +
                             " recording cannot be resumed by this build");
  std::uint64_t keep = rec.torn ? rec.torn_at : rec.bytes;
  *first_missing = 0;
  if (!rec.records.empty()) {
    const std::uint64_t last = rec.records.back().step();
    *first_missing = last + 1;
    if (rec.torn) {  // the last step may be cut short: drop it whole, it is recorded again
      *first_missing = last;
      for (std::size_t i = rec.records.size(); i-- > 0 && rec.records[i].step() == last;)
        keep = rec.offsets[i];
    }
  }
  std::unique_ptr<RecordingWriter> w(new RecordingWriter());
  w->path_ = path;
  w->fd_ = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (w->fd_ < 0 || ::ftruncate(w->fd_, static_cast<off_t>(keep)) != 0 ||
      ::lseek(w->fd_, 0, SEEK_END) < 0)
    throw std::runtime_error(path + ": cannot reopen the recording: " + std::strerror(errno));
  std::set<std::uint64_t> steps;
  for (const auto& r : rec.records)
    if (r.step() < *first_missing) ++w->records_, steps.insert(r.step());
  w->committed_ = keep;
  w->steps_ = steps.size();
  return w;
}

RecordingWriter::~RecordingWriter() {
  try {
    FlushBuffer();
  } catch (const RecordingWriteError&) {
    // Already cut back to the last complete step; a destructor must not throw.
  }
  if (fd_ >= 0) ::close(fd_);
}

void RecordingWriter::Append(const google::protobuf::Message& m) {
  const std::string payload = m.SerializeAsString();
  std::string len;
  PutU32(&len, static_cast<std::uint32_t>(payload.size()));
  buffer_ += len;
  PutU32(&buffer_, Crc32(len.data(), len.size()));
  buffer_ += payload;
  PutU32(&buffer_, Crc32(payload.data(), payload.size()));
}

void RecordingWriter::FlushBuffer() {
  if (failed_ || fd_ < 0) {
    buffer_.clear();
    return;
  }
  std::size_t done = 0;
  while (done < buffer_.size()) {
    const ssize_t n = ::write(fd_, buffer_.data() + done, buffer_.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const std::string why = std::strerror(errno);
      failed_ = true;
      buffer_.clear();
      // Drop the partial step so that the file ends at a whole step, not a torn record.
      const bool cut = ::ftruncate(fd_, static_cast<off_t>(committed_)) == 0;
      throw RecordingWriteError(
          path_ + ": write failed: " + why +
          (cut ? " (the recording keeps its " + std::to_string(steps_) + " complete steps)"
               : " (and cutting it back to its last complete step failed too)"));
    }
    done += static_cast<std::size_t>(n);
  }
  committed_ += buffer_.size();
  buffer_.clear();
}

void RecordingWriter::Write(const sim::Envelope& e) {
  Append(ToRecord(e));
  ++records_;
}

void RecordingWriter::EndStep(std::uint64_t step) {
  FlushBuffer();
  steps_ = step + 1;
}

void RecordingWriter::Finish(std::uint64_t steps, const std::string& reason) {
  if (finished_ || failed_) return;
  pb::Record r;
  r.set_topic(255);
  r.set_step(steps);
  r.set_source("logger");
  r.mutable_end()->set_steps(steps);
  r.mutable_end()->set_reason(reason);
  r.mutable_end()->set_end_wall_ns(sim::WallNanos());
  Append(r);
  FlushBuffer();
  if (::fsync(fd_) != 0 && errno != EINVAL) {
    failed_ = true;
    throw RecordingWriteError(path_ +
                              ": cannot sync the recording to disk: " + std::strerror(errno));
  }
  finished_ = true;
}

Recording ReadRecording(const std::string& path, ReadMode mode) {
  return ParseRecording(ReadFile(path), path, mode);
}

namespace {

/// Format 1: varint-delimited messages, no checksums.
void ParseV1(const std::string& data, const std::string& path, Recording* rec) {
  google::protobuf::io::ArrayInputStream raw(data.data() + kMagicSize,
                                             static_cast<int>(data.size() - kMagicSize));
  google::protobuf::io::CodedInputStream in(&raw);
  in.SetTotalBytesLimit(std::numeric_limits<int>::max());
  auto read_one = [&](google::protobuf::Message* m, bool* eof) {
    *eof = false;
    const int start = in.CurrentPosition();
    std::uint32_t size = 0;
    if (!in.ReadVarint32(&size)) {
      *eof = start == static_cast<int>(data.size() - kMagicSize);
      return false;
    }
    const auto limit = in.PushLimit(static_cast<int>(size));
    const bool ok =
        m->ParseFromCodedStream(&in) && in.ConsumedEntireMessage() && in.BytesUntilLimit() == 0;
    in.PopLimit(limit);
    return ok;
  };
  bool eof = false;
  if (!read_one(&rec->header, &eof))
    throw InputError(path, "header",
                     "the recording header is unreadable (file cut before the first step?)");
  for (;;) {
    const std::uint64_t at = kMagicSize + static_cast<std::uint64_t>(in.CurrentPosition());
    pb::Record r;
    if (!read_one(&r, &eof)) {
      if (!eof) rec->torn = true, rec->torn_at = at;
      break;
    }
    if (r.has_end()) {
      rec->has_end = true;
      rec->end = r.end();
      continue;
    }
    rec->records.push_back(std::move(r));
    rec->offsets.push_back(at);
  }
}

/// Format 2: checksummed frames; damaged ones are skipped and noted in rec->damage.
void ParseV2(const std::string& data, const std::string& path, Recording* rec) {
  std::string_view payload;
  std::size_t pos = kMagicSize, next = 0;
  const Frame head = ReadFrame(data, pos, &payload, &next);
  if (head == Frame::kEof || head == Frame::kTorn)
    throw InputError(path, "header",
                     "the recording header is unreadable (file cut before the first step?)");
  if (head != Frame::kOk ||
      !rec->header.ParseFromArray(payload.data(), static_cast<int>(payload.size()))) {
    Damage d;
    d.offset = pos;
    d.what = "header checksum mismatch (the header is damaged: nothing can be salvaged)";
    throw DamagedRecording(path, d);
  }
  pos = next;
  std::uint64_t index = 0, last_step = 0;
  auto note = [&](const char* what) {
    if (!rec->damage) {
      rec->damage = Damage{};
      rec->damage->offset = pos;
      rec->damage->index = index;
      rec->damage->after_step = last_step;
      rec->damage->what = what;
    }
    ++rec->damage->bad_records;
  };
  for (;; ++index) {
    const Frame f = ReadFrame(data, pos, &payload, &next);
    if (f == Frame::kEof) break;
    if (f == Frame::kTorn) {
      rec->torn = true, rec->torn_at = pos;
      break;
    }
    if (f == Frame::kBadLength) {
      note("length checksum mismatch");
      pos = Resync(data, pos + 1);
      continue;
    }
    pb::Record r;
    if (f == Frame::kBadPayload ||
        !r.ParseFromArray(payload.data(), static_cast<int>(payload.size()))) {
      note(f == Frame::kBadPayload ? "payload checksum mismatch" : "record does not parse");
      pos = next;
      continue;
    }
    const std::uint64_t at = pos;
    pos = next;
    last_step = r.step();
    if (rec->damage) ++rec->damage->good_after;
    if (r.has_end()) {
      rec->has_end = true;
      rec->end = r.end();
      continue;
    }
    rec->records.push_back(std::move(r));
    rec->offsets.push_back(at);
  }
}

}  // namespace

Recording ParseRecording(const std::string& data, const std::string& path, ReadMode mode) {
  Recording rec;
  rec.bytes = data.size();
  if (data.size() >= kMagicSize && data.compare(0, kMagicSize, kMagic) == 0) {
    rec.format = 2;
    ParseV2(data, path, &rec);
  } else if (data.size() >= kMagicSize && data.compare(0, kMagicSize, kMagicV1) == 0) {
    rec.format = 1;
    ParseV1(data, path, &rec);
  } else {
    throw InputError(
        path, "", "not a vigil recording (expected the bytes VIGILRC2 or VIGILREC at the start)");
  }
  rec.header_sha_ok = Sha256Hex(rec.header.scenario_json()) == rec.header.scenario_sha256();
  if (!rec.header_sha_ok) {
    Damage d;
    d.offset = kMagicSize;
    d.what = "header: the scenario text does not match its stored SHA-256";
    if (mode == ReadMode::kStrict) throw DamagedRecording(path, d);
    if (!rec.damage) rec.damage = d;
  }
  if (rec.damage && mode == ReadMode::kStrict) throw DamagedRecording(path, *rec.damage);
  return rec;
}

}  // namespace vigil::io
