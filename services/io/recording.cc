#include "services/io/recording.h"

#include <fcntl.h>
#include <openssl/sha.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <limits>
#include <stdexcept>

#include <google/protobuf/descriptor.pb.h>
#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>

#include "scenario.pb.h"
#include "services/convert/recording_convert.h"
#include "services/io/input_error.h"
#include "services/io/json_message.h"
#include "sim/envelope.h"

namespace vigil::io {

namespace {
constexpr char kMagic[] = "VIGILREC";
constexpr std::size_t kMagicSize = 8;

void AddFile(const google::protobuf::FileDescriptor* f, google::protobuf::FileDescriptorSet* set) {
  for (const auto& existing : set->file())
    if (existing.name() == f->name()) return;
  for (int i = 0; i < f->dependency_count(); ++i) AddFile(f->dependency(i), set);
  f->CopyTo(set->add_file());
}
}  // namespace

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
  h.set_format_version(1);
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
  AddFile(pb::Record::descriptor()->file(), h.mutable_descriptors());
  AddFile(pb::Scenario::descriptor()->file(), h.mutable_descriptors());
  return h;
}

RecordingWriter::RecordingWriter(const std::string& path, const pb::RecordingHeader& header)
    : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw std::runtime_error(path + ": cannot create recording: " + std::strerror(errno));
  buffer_.assign(kMagic, kMagicSize);
  Append(header);
  FlushBuffer();
}

std::unique_ptr<RecordingWriter> RecordingWriter::Resume(const std::string& path,
                                                         std::uint64_t* first_missing) {
  const Recording rec = ReadRecording(path);
  if (rec.has_end)
    throw std::runtime_error(path + ": the run recorded in it has ended; nothing to resume");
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
  for (const auto& r : rec.records) w->records_ += r.step() < *first_missing;
  return w;
}

RecordingWriter::~RecordingWriter() {
  FlushBuffer();
  if (fd_ >= 0) ::close(fd_);
}

void RecordingWriter::Append(const google::protobuf::Message& m) {
  std::string bytes;
  {
    google::protobuf::io::StringOutputStream raw(&bytes);
    google::protobuf::io::CodedOutputStream out(&raw);
    out.WriteVarint32(static_cast<std::uint32_t>(m.ByteSizeLong()));
    m.SerializeWithCachedSizes(&out);
  }
  buffer_ += bytes;
}

void RecordingWriter::FlushBuffer() {
  std::size_t done = 0;
  while (fd_ >= 0 && done < buffer_.size()) {
    const ssize_t n = ::write(fd_, buffer_.data() + done, buffer_.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw std::runtime_error(path_ + ": write failed: " + std::strerror(errno));
    done += static_cast<std::size_t>(n);
  }
  buffer_.clear();
}

void RecordingWriter::Write(const sim::Envelope& e) {
  Append(convert::ToRecord(e));
  ++records_;
}

void RecordingWriter::EndStep(std::uint64_t) { FlushBuffer(); }

void RecordingWriter::Finish(std::uint64_t steps, const std::string& reason) {
  if (finished_) return;
  pb::Record r;
  r.set_topic(255);
  r.set_step(steps);
  r.set_source("logger");
  r.mutable_end()->set_steps(steps);
  r.mutable_end()->set_reason(reason);
  r.mutable_end()->set_end_wall_ns(sim::WallNanos());
  Append(r);
  FlushBuffer();
  ::fsync(fd_);
  finished_ = true;
}

Recording ReadRecording(const std::string& path) { return ParseRecording(ReadFile(path), path); }

Recording ParseRecording(const std::string& data, const std::string& path) {
  Recording rec;
  rec.bytes = data.size();
  if (data.size() < kMagicSize || data.compare(0, kMagicSize, kMagic) != 0)
    throw InputError(path, "", "not a vigil recording (expected the bytes VIGILREC at the start)");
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
  if (!read_one(&rec.header, &eof))
    throw InputError(path, "header",
                     "the recording header is unreadable (file cut before the first step?)");
  for (;;) {
    const std::uint64_t at = kMagicSize + static_cast<std::uint64_t>(in.CurrentPosition());
    pb::Record r;
    if (!read_one(&r, &eof)) {
      if (!eof) rec.torn = true, rec.torn_at = at;
      break;
    }
    if (r.has_end()) {
      rec.has_end = true;
      rec.end = r.end();
      continue;
    }
    rec.records.push_back(std::move(r));
    rec.offsets.push_back(at);
  }
  return rec;
}

}  // namespace vigil::io
