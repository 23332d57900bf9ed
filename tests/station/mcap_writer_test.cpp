// The MCAP writer (station/record/mcap_writer.hpp) read back by a reader written here from
// the specification alone: the structure (magic, records, Data End, summary, summary
// offsets, footer), every CRC (data section, each chunk, the summary), and the index: each
// Chunk Index leads to its chunk, each Message Index entry to a message with that log time,
// the Statistics count every message. An independent reader (@mcap/core) checks the same
// files in the end-to-end test.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "protocol/crc32.hpp"
#include "record/mcap_writer.hpp"

namespace stewart::record {
namespace {

using Bytes = std::vector<std::uint8_t>;

struct Cursor {
  const Bytes& b;
  std::size_t at;
  bool ok = true;
  std::uint64_t le(int n) {
    if (at + static_cast<std::size_t>(n) > b.size()) {
      ok = false;
      return 0;
    }
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(b[at + static_cast<std::size_t>(i)]) << (8 * i);
    at += static_cast<std::size_t>(n);
    return v;
  }
  std::string str() {
    const auto n = static_cast<std::size_t>(le(4));
    if (!ok || at + n > b.size()) {
      ok = false;
      return {};
    }
    std::string s(b.begin() + static_cast<long>(at), b.begin() + static_cast<long>(at + n));
    at += n;
    return s;
  }
};

std::uint32_t crc(const Bytes& b, std::size_t from, std::size_t to) {
  protocol::Crc32 c;
  c.add(b.data() + from, to - from);
  return c.value();
}

struct Record {
  std::uint8_t op;
  std::size_t start;    // of the opcode
  std::size_t content;  // of the content
  std::size_t end;
};

// The records from `at` to `end`; false if one runs past it.
bool records(const Bytes& b, std::size_t at, std::size_t end, std::vector<Record>& out) {
  while (at < end) {
    if (at + 9 > end) return false;
    Cursor c{b, at + 1};
    const std::uint64_t len = c.le(8);
    if (c.at + len > end) return false;
    out.push_back(Record{b[at], at, c.at, static_cast<std::size_t>(c.at + len)});
    at = static_cast<std::size_t>(c.at + len);
  }
  return true;
}

std::string temp_path() {
  char p[] = "/tmp/stewart_mcap_XXXXXX";
  const int fd = mkstemp(p);
  if (fd >= 0) close(fd);
  return p;
}

Bytes slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

TEST(McapWriter, WritesAFileAnIndexedReaderCanTrust) {
  const std::string path = temp_path();
  McapWriter w;
  ASSERT_TRUE(w.open(path, "", "stewart test", 4096)) << w.error();
  const std::uint16_t s1 = w.add_schema("stewart.Telemetry", "jsonschema", R"({"type":"object"})");
  const std::uint16_t c1 = w.add_channel(s1, "/telemetry", "json", {{"rate_hz", "100"}});
  const std::uint16_t c2 = w.add_channel(0, "/link/raw", "", {});
  ASSERT_EQ(s1, 1);
  ASSERT_EQ(c1, 1);
  ASSERT_EQ(c2, 2);
  // 500 messages on one channel, 250 on the other: several chunks of 4 KiB.
  std::map<std::uint64_t, std::uint16_t> sent;  // log time -> channel
  for (std::uint32_t k = 0; k < 500; ++k) {
    const std::uint64_t t = 1'000'000'000ULL + k * 10'000'000ULL;
    const std::string json = R"({"seq":)" + std::to_string(k) + "}";
    ASSERT_TRUE(w.write(c1, k, t, t / 2, json));
    sent[t] = c1;
    if (k % 2 == 0) {
      const std::uint8_t raw[5] = {0, 1, 2, 3, static_cast<std::uint8_t>(k)};
      ASSERT_TRUE(w.write(c2, k / 2, t + 1, t + 1, raw, sizeof raw));
      sent[t + 1] = c2;
    }
  }
  EXPECT_FALSE(w.write(7, 0, 0, 0, nullptr, 0)) << "an unknown channel";
  ASSERT_TRUE(w.close()) << w.error();
  EXPECT_EQ(w.messages(), 750U);

  const Bytes b = slurp(path);
  ASSERT_GT(b.size(), 16U);
  const std::string magic("\x89MCAP0\r\n", 8);
  ASSERT_EQ(std::string(b.begin(), b.begin() + 8), magic);
  ASSERT_EQ(std::string(b.end() - 8, b.end()), magic);

  // Footer: the last record before the trailing magic.
  const std::size_t footer = b.size() - 8 - (1 + 8 + 20);
  ASSERT_EQ(b[footer], 0x02);
  Cursor f{b, footer + 9};
  const auto summary_start = static_cast<std::size_t>(f.le(8));
  const auto summary_offset_start = static_cast<std::size_t>(f.le(8));
  const auto summary_crc = static_cast<std::uint32_t>(f.le(4));
  EXPECT_EQ(summary_crc, crc(b, summary_start, footer + 9 + 16));

  // The data section: Header first, Data End last, with the CRC of all before it.
  std::vector<Record> data;
  ASSERT_TRUE(records(b, 8, summary_start, data));
  ASSERT_FALSE(data.empty());
  EXPECT_EQ(data.front().op, 0x01);
  ASSERT_EQ(data.back().op, 0x0F);
  Cursor de{b, data.back().content};
  EXPECT_EQ(de.le(4), crc(b, 0, data.back().start));

  // Chunks: their CRCs, and the messages inside (with their channels' records first).
  std::map<std::size_t, std::size_t> chunk_at;  // file offset -> index in `data`
  std::uint64_t messages = 0;
  std::map<std::uint64_t, std::uint16_t> got;
  std::map<std::uint16_t, bool> channel_seen;
  for (std::size_t i = 0; i < data.size(); ++i) {
    if (data[i].op != 0x06) continue;
    chunk_at[data[i].start] = i;
    Cursor c{b, data[i].content};
    c.le(8);
    c.le(8);
    const auto size = static_cast<std::size_t>(c.le(8));
    const auto chunk_crc = static_cast<std::uint32_t>(c.le(4));
    EXPECT_EQ(c.str(), "");
    ASSERT_EQ(c.le(8), size);
    const std::size_t inner = c.at;
    EXPECT_EQ(chunk_crc, crc(b, inner, inner + size));
    std::vector<Record> in;
    ASSERT_TRUE(records(b, inner, inner + size, in));
    for (const Record& r : in) {
      if (r.op == 0x04) channel_seen[static_cast<std::uint16_t>(Cursor{b, r.content}.le(2))] = true;
      if (r.op != 0x05) continue;
      Cursor m{b, r.content};
      const auto ch = static_cast<std::uint16_t>(m.le(2));
      EXPECT_TRUE(channel_seen[ch]) << "a message before its channel";
      m.le(4);
      got[m.le(8)] = ch;
      ++messages;
    }
  }
  EXPECT_GT(chunk_at.size(), 3U);
  EXPECT_EQ(messages, 750U);
  EXPECT_EQ(got, sent);

  // Summary: groups by opcode, each one a Summary Offset points at.
  std::vector<Record> summary;
  ASSERT_TRUE(records(b, summary_start, summary_offset_start, summary));
  std::vector<Record> offsets;
  ASSERT_TRUE(records(b, summary_offset_start, footer, offsets));
  std::map<std::uint8_t, std::pair<std::size_t, std::size_t>> groups;
  for (const Record& o : offsets) {
    ASSERT_EQ(o.op, 0x0E);
    Cursor c{b, o.content};
    const auto op = static_cast<std::uint8_t>(c.le(1));
    const auto start = static_cast<std::size_t>(c.le(8));
    const auto len = static_cast<std::size_t>(c.le(8));
    groups[op] = {start, len};
  }
  for (const Record& r : summary) {
    ASSERT_TRUE(groups.count(r.op)) << int{r.op};
    EXPECT_GE(r.start, groups[r.op].first);
    EXPECT_LE(r.end, groups[r.op].first + groups[r.op].second);
  }
  EXPECT_TRUE(groups.count(0x03) && groups.count(0x04) && groups.count(0x0B) && groups.count(0x08));

  // Statistics, and every Chunk Index leading to its chunk and its message indexes.
  std::uint64_t indexed = 0;
  for (const Record& r : summary) {
    Cursor c{b, r.content};
    if (r.op == 0x0B) {
      EXPECT_EQ(c.le(8), 750U);
      EXPECT_EQ(c.le(2), 1U);
      EXPECT_EQ(c.le(4), 2U);
      c.le(4);
      c.le(4);
      EXPECT_EQ(c.le(4), chunk_at.size());
      EXPECT_EQ(c.le(8), 1'000'000'000ULL);
      EXPECT_EQ(c.le(8), 1'000'000'000ULL + 499 * 10'000'000ULL);
    }
    if (r.op != 0x08) continue;
    const std::uint64_t t0 = c.le(8), t1 = c.le(8);
    const auto at = static_cast<std::size_t>(c.le(8));
    const auto len = static_cast<std::size_t>(c.le(8));
    ASSERT_TRUE(chunk_at.count(at)) << "a chunk index that points at no chunk";
    EXPECT_EQ(data[chunk_at[at]].end - data[chunk_at[at]].start, len);
    const std::size_t map_end = static_cast<std::size_t>(c.le(4)) + c.at;
    const std::size_t inner = data[chunk_at[at]].content + 8 + 8 + 8 + 4 + 4 + 8;
    while (c.at < map_end) {
      const auto ch = static_cast<std::uint16_t>(c.le(2));
      const auto mi = static_cast<std::size_t>(c.le(8));
      ASSERT_EQ(b[mi], 0x07);
      Cursor m{b, mi + 9};
      EXPECT_EQ(m.le(2), ch);
      const std::size_t end = static_cast<std::size_t>(m.le(4)) + m.at;
      while (m.at < end) {
        const std::uint64_t t = m.le(8);
        const auto off = static_cast<std::size_t>(m.le(8));
        EXPECT_GE(t, t0);
        EXPECT_LE(t, t1);
        ASSERT_EQ(b[inner + off], 0x05);
        Cursor msg{b, inner + off + 9};
        EXPECT_EQ(msg.le(2), ch);
        msg.le(4);
        EXPECT_EQ(msg.le(8), t);
        ++indexed;
      }
    }
  }
  EXPECT_EQ(indexed, 750U);
  std::remove(path.c_str());
}

TEST(McapWriter, AnEmptyRecordingIsStillAValidFile) {
  const std::string path = temp_path();
  McapWriter w;
  ASSERT_TRUE(w.open(path, "", "stewart test"));
  ASSERT_TRUE(w.close());
  const Bytes b = slurp(path);
  EXPECT_EQ(std::string(b.end() - 8, b.end()), std::string("\x89MCAP0\r\n", 8));
  EXPECT_FALSE(w.close()) << "closed twice";
  std::remove(path.c_str());
}

TEST(McapWriter, AFileThatCannotBeWrittenSaysSo) {
  McapWriter w;
  EXPECT_FALSE(w.open("/nonexistent-dir/x.mcap", "", "stewart test"));
  EXPECT_NE(w.error().find("cannot write"), std::string::npos);
  EXPECT_EQ(w.add_schema("a", "b", "c"), 0);
  EXPECT_FALSE(w.write(1, 0, 0, 0, nullptr, 0));
}

}  // namespace
}  // namespace stewart::record
