#include "services/io/mcap_writer.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "services/io/crc32.h"

namespace vigil::io {

namespace {
constexpr char kMagic[] = "\x89MCAP0\r\n";
constexpr std::size_t kMagicSize = 8;

// Opcodes (the specification's "Records" section).
enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

template <typename T>
void Put(std::string* s, T v) {
  for (std::size_t k = 0; k < sizeof(T); ++k)
    s->push_back(static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * k)) & 0xffu));
}

void PutString(std::string* s, const std::string& v) {  // uint32 length, then the bytes
  Put<std::uint32_t>(s, static_cast<std::uint32_t>(v.size()));
  *s += v;
}

/// `<opcode><uint64 content length><content>`.
std::string Frame(Op op, const std::string& content) {
  std::string r;
  r.push_back(static_cast<char>(op));
  Put<std::uint64_t>(&r, content.size());
  return r + content;
}
}  // namespace

McapWriter::McapWriter(const std::string& profile, const std::string& library,
                       std::size_t chunk_bytes)
    : chunk_bytes_(chunk_bytes) {
  out_.assign(kMagic, kMagicSize);
  std::string h;
  PutString(&h, profile);
  PutString(&h, library);
  out_ += Frame(kHeader, h);
}

std::uint16_t McapWriter::AddSchema(const std::string& name, const std::string& encoding,
                                    const std::string& data) {
  if (finished_ || schemas_.size() >= 0xfffe) throw std::logic_error("McapWriter: AddSchema");
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);
  std::string c;
  Put<std::uint16_t>(&c, id);
  PutString(&c, name);
  PutString(&c, encoding);
  PutString(&c, data);  // uint32 length-prefixed bytes: the same layout as a String
  schemas_.push_back(Frame(kSchema, c));
  chunk_ += schemas_.back();
  return id;
}

std::uint16_t McapWriter::AddChannel(std::uint16_t schema_id, const std::string& topic,
                                     const std::string& message_encoding,
                                     const std::map<std::string, std::string>& metadata) {
  if (finished_ || schema_id > schemas_.size() || channels_.size() >= 0xfffe)
    throw std::logic_error("McapWriter: AddChannel");
  const auto id = static_cast<std::uint16_t>(channels_.size() + 1);
  std::string c;
  Put<std::uint16_t>(&c, id);
  Put<std::uint16_t>(&c, schema_id);
  PutString(&c, topic);
  PutString(&c, message_encoding);
  std::string map;
  for (const auto& [k, v] : metadata) PutString(&map, k), PutString(&map, v);
  PutString(&c, map);  // Map: uint32 byte length, then the entries
  channels_.push_back(Frame(kChannel, c));
  chunk_ += channels_.back();
  return id;
}

void McapWriter::AddMessage(std::uint16_t channel_id, std::uint32_t sequence,
                            std::uint64_t log_time, std::uint64_t publish_time,
                            const std::string& data) {
  if (finished_ || channel_id == 0 || channel_id > channels_.size())
    throw std::logic_error("McapWriter: AddMessage on an unknown channel");
  std::string c;
  Put<std::uint16_t>(&c, channel_id);
  Put<std::uint32_t>(&c, sequence);
  Put<std::uint64_t>(&c, log_time);
  Put<std::uint64_t>(&c, publish_time);
  chunk_index_[channel_id].push_back({log_time, chunk_.size()});
  chunk_ += Frame(kMessage, c + data);
  if (!chunk_has_messages_) chunk_start_ = chunk_end_ = log_time;
  chunk_start_ = std::min(chunk_start_, log_time);
  chunk_end_ = std::max(chunk_end_, log_time);
  chunk_has_messages_ = true;
  if (message_count_ == 0) first_time_ = last_time_ = log_time;
  first_time_ = std::min(first_time_, log_time);
  last_time_ = std::max(last_time_, log_time);
  ++message_count_;
  ++per_channel_[channel_id];
  if (chunk_.size() >= chunk_bytes_) CloseChunk();
}

void McapWriter::CloseChunk() {
  if (chunk_.empty()) return;
  const std::uint64_t chunk_offset = out_.size();
  std::string c;
  Put<std::uint64_t>(&c, chunk_has_messages_ ? chunk_start_ : 0);
  Put<std::uint64_t>(&c, chunk_has_messages_ ? chunk_end_ : 0);
  Put<std::uint64_t>(&c, chunk_.size());
  Put<std::uint32_t>(&c, Crc32(chunk_.data(), chunk_.size()));
  PutString(&c, "");  // no compression
  Put<std::uint64_t>(&c, chunk_.size());
  out_ += Frame(kChunk, c + chunk_);
  const std::uint64_t chunk_length = out_.size() - chunk_offset;

  // One Message Index per channel with messages in the chunk, in log-time order.
  std::string offsets;
  const std::uint64_t index_start = out_.size();
  for (auto& [channel, entries] : chunk_index_) {
    std::stable_sort(entries.begin(), entries.end(), [](const IndexEntry& a, const IndexEntry& b) {
      return a.log_time < b.log_time;
    });
    Put<std::uint16_t>(&offsets, channel);
    Put<std::uint64_t>(&offsets, out_.size());
    std::string m;
    Put<std::uint16_t>(&m, channel);
    std::string array;
    for (const auto& e : entries) Put<std::uint64_t>(&array, e.log_time), Put(&array, e.offset);
    PutString(&m, array);  // Array: uint32 byte length, then the tuples
    out_ += Frame(kMessageIndex, m);
  }

  std::string ci;
  Put<std::uint64_t>(&ci, chunk_has_messages_ ? chunk_start_ : 0);
  Put<std::uint64_t>(&ci, chunk_has_messages_ ? chunk_end_ : 0);
  Put<std::uint64_t>(&ci, chunk_offset);
  Put<std::uint64_t>(&ci, chunk_length);
  PutString(&ci, offsets);
  Put<std::uint64_t>(&ci, out_.size() - index_start);
  PutString(&ci, "");
  Put<std::uint64_t>(&ci, chunk_.size());  // compressed size = uncompressed (no compression)
  Put<std::uint64_t>(&ci, chunk_.size());
  chunk_indexes_.push_back(Frame(kChunkIndex, ci));

  chunk_.clear();
  chunk_index_.clear();
  chunk_has_messages_ = false;
}

std::string McapWriter::Finish() {
  if (finished_) throw std::logic_error("McapWriter: Finish twice");
  CloseChunk();
  finished_ = true;
  std::string de;
  Put<std::uint32_t>(&de, Crc32(out_.data(), out_.size()));  // magic, header and data records
  out_ += Frame(kDataEnd, de);

  // Summary: one group per opcode, each located by a Summary Offset record.
  const std::uint64_t summary_start = out_.size();
  std::vector<std::pair<Op, std::pair<std::uint64_t, std::uint64_t>>> groups;
  auto group = [&](Op op, const std::vector<std::string>& records) {
    if (records.empty()) return;
    const std::uint64_t start = out_.size();
    for (const auto& r : records) out_ += r;
    groups.push_back({op, {start, out_.size() - start}});
  };
  group(kSchema, schemas_);
  group(kChannel, channels_);
  std::string st;
  Put<std::uint64_t>(&st, message_count_);
  Put<std::uint16_t>(&st, schemas_.size());
  Put<std::uint32_t>(&st, channels_.size());
  Put<std::uint32_t>(&st, 0);  // attachments
  Put<std::uint32_t>(&st, 0);  // metadata
  Put<std::uint32_t>(&st, chunk_indexes_.size());
  Put<std::uint64_t>(&st, first_time_);
  Put<std::uint64_t>(&st, last_time_);
  std::string counts;
  for (const auto& [channel, n] : per_channel_) Put(&counts, channel), Put(&counts, n);
  PutString(&st, counts);
  group(kStatistics, {Frame(kStatistics, st)});
  group(kChunkIndex, chunk_indexes_);

  const std::uint64_t offsets_start = out_.size();
  for (const auto& [op, range] : groups) {
    std::string so;
    Put<std::uint8_t>(&so, op);
    Put<std::uint64_t>(&so, range.first);
    Put<std::uint64_t>(&so, range.second);
    out_ += Frame(kSummaryOffset, so);
  }

  std::string footer(1, static_cast<char>(kFooter));
  Put<std::uint64_t>(&footer, 20);  // summary_start, summary_offset_start, summary_crc
  Put<std::uint64_t>(&footer, summary_start);
  Put<std::uint64_t>(&footer, offsets_start);
  std::uint32_t crc = Crc32(out_.data() + summary_start, out_.size() - summary_start);
  crc = Crc32(footer.data(), footer.size(), crc);  // up to the end of summary_offset_start
  Put<std::uint32_t>(&footer, crc);
  out_ += footer;
  out_.append(kMagic, kMagicSize);
  return std::move(out_);
}

}  // namespace vigil::io
