// The MCAP writer (services/io/mcap_writer.h), read back by a small reader written here from the
// specification: footer and summary CRC, summary offsets, chunk indexes pointing at chunks whose
// CRC matches, message indexes pointing at the messages they name, statistics, Data End's CRC.
#include <gtest/gtest.h>

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "services/io/crc32.h"
#include "services/io/mcap_writer.h"

namespace vigil {
namespace {

constexpr char kMagic[] = "\x89MCAP0\r\n";

std::uint64_t Le(const std::string& s, std::size_t at, int bytes) {
  if (at + static_cast<std::size_t>(bytes) > s.size()) throw std::out_of_range("read past the end");
  std::uint64_t v = 0;
  for (int k = bytes - 1; k >= 0; --k)
    v = (v << 8) | static_cast<unsigned char>(s[at + static_cast<std::size_t>(k)]);
  return v;
}

struct Rec {
  int op;
  std::size_t at;       ///< offset of the opcode
  std::size_t content;  ///< offset of the content
  std::size_t length;   ///< content length
  std::size_t end() const { return content + length; }
};
Rec RecordAt(const std::string& s, std::size_t at) {
  return {static_cast<unsigned char>(s.at(at)), at, at + 9,
          static_cast<std::size_t>(Le(s, at + 1, 8))};
}

/// What the checks found: every index followed, every CRC checked.
struct Read {
  std::uint64_t message_count = 0, chunk_count = 0, indexed_messages = 0;
  std::map<std::uint16_t, std::uint64_t> per_channel;
  std::map<int, int> groups;  ///< opcode -> records in its summary group
  std::vector<std::uint64_t> indexed_times;
};

/// Throws std::runtime_error naming the first thing that does not match the specification.
Read Check(const std::string& f) {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::runtime_error(what);
  };
  Read r;
  require(f.size() >= 8 + 9 + 29 + 8, "too short");
  require(f.compare(0, 8, kMagic, 8) == 0 && f.compare(f.size() - 8, 8, kMagic, 8) == 0, "magic");
  const std::size_t footer = f.size() - 8 - 29;
  const Rec fr = RecordAt(f, footer);
  require(fr.op == 0x02 && fr.length == 20, "footer");
  const auto summary_start = Le(f, fr.content, 8), offsets_start = Le(f, fr.content + 8, 8);
  const auto summary_crc = static_cast<std::uint32_t>(Le(f, fr.content + 16, 4));
  require(io::Crc32(f.data() + summary_start, footer + 1 + 8 + 16 - summary_start) == summary_crc,
          "summary CRC");
  const Rec de = RecordAt(f, summary_start - 13);
  require(de.op == 0x0F && de.length == 4, "Data End before the summary");
  require(io::Crc32(f.data(), de.at) == Le(f, de.content, 4), "data section CRC");

  for (std::size_t at = offsets_start; at < footer;) {  // Summary Offsets -> groups
    const Rec so = RecordAt(f, at);
    require(so.op == 0x0E, "summary offset record");
    const int op = static_cast<int>(Le(f, so.content, 1));
    const auto start = Le(f, so.content + 1, 8), length = Le(f, so.content + 9, 8);
    for (std::size_t g = start; g < start + length;) {
      const Rec in = RecordAt(f, g);
      require(in.op == op, "a group holds only its opcode");
      ++r.groups[op];
      if (op == 0x0B) {  // Statistics
        r.message_count = Le(f, in.content, 8);
        r.chunk_count = Le(f, in.content + 8 + 2 + 4 + 4 + 4, 4);
        const std::size_t map = in.content + 8 + 2 + 4 * 4 + 16;
        for (std::size_t e = map + 4; e < map + 4 + Le(f, map, 4); e += 10)
          r.per_channel[static_cast<std::uint16_t>(Le(f, e, 2))] = Le(f, e + 2, 8);
      }
      if (op == 0x08) {  // Chunk Index -> the Chunk and its Message Indexes
        const auto chunk_at = Le(f, in.content + 16, 8), chunk_len = Le(f, in.content + 24, 8);
        const Rec ch = RecordAt(f, chunk_at);
        require(ch.op == 0x06 && ch.end() - ch.at == chunk_len, "chunk index -> chunk");
        const auto size = Le(f, ch.content + 16, 8);
        const auto crc = Le(f, ch.content + 24, 4);
        const std::size_t comp = ch.content + 28;
        require(Le(f, comp, 4) == 0, "uncompressed chunk");
        const std::size_t records = comp + 4 + 8;
        require(Le(f, comp + 4, 8) == size, "chunk records length");
        require(io::Crc32(f.data() + records, size) == crc, "chunk CRC");
        const std::size_t map = in.content + 32;
        for (std::size_t e = map + 4; e < map + 4 + Le(f, map, 4); e += 10) {
          const auto channel = Le(f, e, 2);
          const Rec mi = RecordAt(f, Le(f, e + 2, 8));
          require(mi.op == 0x07 && Le(f, mi.content, 2) == channel, "message index");
          std::uint64_t last = 0;
          const std::size_t arr = mi.content + 2;
          for (std::size_t t = arr + 4; t < arr + 4 + Le(f, arr, 4); t += 16) {
            const auto time = Le(f, t, 8), off = Le(f, t + 8, 8);
            require(time >= last, "message index in log-time order");
            last = time;
            const Rec m = RecordAt(f, records + off);
            require(
                m.op == 0x05 && Le(f, m.content, 2) == channel && Le(f, m.content + 6, 8) == time,
                "message index -> message");
            ++r.indexed_messages;
            r.indexed_times.push_back(time);
          }
        }
      }
      g = in.end();
    }
    at = so.end();
  }
  return r;
}

std::string ThreeChannels(std::size_t chunk_bytes) {
  io::McapWriter w("x-test", "vigil test", chunk_bytes);
  const auto a = w.AddSchema("A", "jsonschema", "{}");
  const auto b = w.AddSchema("B", "protobuf", std::string("\x0a\x00", 2));
  const auto c1 = w.AddChannel(a, "/a", "json", {{"k", "v"}});
  const auto c2 = w.AddChannel(b, "/b", "protobuf");
  const auto c3 = w.AddChannel(b, "/c", "protobuf");
  for (std::uint32_t i = 0; i < 50; ++i) {
    // Channel 3's messages go back in time inside a chunk: its index must be sorted.
    const std::uint64_t t = i % 5 == 4 ? (i - 2) * 1000 : i * 1000;
    w.AddMessage(i % 5 == 4 ? c3 : (i % 2 ? c2 : c1), i, t, t + 1, "payload " + std::to_string(i));
  }
  EXPECT_EQ(w.messages(), 50u);
  EXPECT_EQ(w.channels(), 3u);
  EXPECT_EQ(w.schemas(), 2u);
  return w.Finish();
}

TEST(McapWriter, EveryIndexLeadsToTheRecordItNamesAndEveryCrcMatches) {
  const std::string f = ThreeChannels(200);
  const Read r = Check(f);
  EXPECT_EQ(r.message_count, 50u);
  EXPECT_EQ(r.indexed_messages, 50u) << "each message reachable through the indexes once";
  EXPECT_GT(r.chunk_count, 3u) << "200-byte chunks: several";
  EXPECT_EQ(r.groups.at(0x08), static_cast<int>(r.chunk_count));
  EXPECT_EQ(r.groups.at(0x03), 2);
  EXPECT_EQ(r.groups.at(0x04), 3);
  EXPECT_EQ(r.groups.at(0x0B), 1);
  std::uint64_t sum = 0;
  for (const auto& [ch, n] : r.per_channel) sum += n;
  EXPECT_EQ(sum, 50u);
  EXPECT_EQ(r.per_channel.at(3), 10u);
}

TEST(McapWriter, OneLargeChunkHoldsEverything) {
  const Read r = Check(ThreeChannels(1 << 20));
  EXPECT_EQ(r.chunk_count, 1u);
  EXPECT_EQ(r.indexed_messages, 50u);
}

TEST(McapWriter, ADamagedByteFailsACrc) {
  std::string f = ThreeChannels(200);
  ASSERT_NO_THROW(Check(f));
  const std::size_t at = f.find("payload 17");
  ASSERT_NE(at, std::string::npos);
  f[at] = 'P';
  EXPECT_THROW(Check(f), std::runtime_error);
}

TEST(McapWriter, AFileWithoutMessagesIsStillValid) {
  io::McapWriter w("", "vigil test");
  const Read r = Check(w.Finish());
  EXPECT_EQ(r.message_count, 0u);
  EXPECT_EQ(r.chunk_count, 0u);
}

TEST(McapWriter, AMessageOnAnUnknownChannelIsALogicError) {
  io::McapWriter w("", "vigil test");
  EXPECT_THROW(w.AddMessage(1, 0, 0, 0, "x"), std::logic_error);
  w.AddChannel(0, "/no-schema", "json");
  EXPECT_NO_THROW(w.AddMessage(1, 0, 0, 0, "x"));
  (void)w.Finish();
  EXPECT_THROW(w.AddMessage(1, 0, 0, 0, "x"), std::logic_error);
}

}  // namespace
}  // namespace vigil
