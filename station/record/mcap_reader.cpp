#include "record/mcap_reader.hpp"

#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include "protocol/crc32.hpp"

namespace stewart::record {

namespace {

constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
constexpr std::uint8_t kOpChannel = 0x04, kOpMessage = 0x05, kOpChunk = 0x06, kOpFooter = 0x02;
// A record longer than this is not one of ours, nor a sane one: refused, not allocated.
constexpr std::uint64_t kMaxRecord = 256ULL << 20;

struct Cursor {
  const std::uint8_t* p;
  std::size_t n;
  std::size_t at = 0;
  bool ok = true;
  std::uint64_t uint(int bytes) {
    if (n - at < static_cast<std::size_t>(bytes)) {
      ok = false;
      return 0;
    }
    std::uint64_t v = 0;
    for (int i = 0; i < bytes; ++i) v |= static_cast<std::uint64_t>(p[at + i]) << (8 * i);
    at += static_cast<std::size_t>(bytes);
    return v;
  }
  std::string str() {
    const std::uint64_t len = uint(4);
    if (!ok || n - at < len) {
      ok = false;
      return {};
    }
    std::string s(reinterpret_cast<const char*>(p + at), static_cast<std::size_t>(len));
    at += static_cast<std::size_t>(len);
    return s;
  }
};

// One record's body: channel or message; everything else is skipped. False on a damaged
// body; `stop` when the visitor wants no more.
bool visit(std::uint8_t op, const std::uint8_t* body, std::size_t n, McapVisitor& v, bool& stop) {
  Cursor c{body, n};
  if (op == kOpChannel) {
    McapChannel ch;
    ch.id = static_cast<std::uint16_t>(c.uint(2));
    ch.schema_id = static_cast<std::uint16_t>(c.uint(2));
    ch.topic = c.str();
    ch.message_encoding = c.str();
    if (!c.ok) return false;
    v.on_channel(ch);
  } else if (op == kOpMessage) {
    McapMessage m;
    m.channel_id = static_cast<std::uint16_t>(c.uint(2));
    m.sequence = static_cast<std::uint32_t>(c.uint(4));
    m.log_time_ns = c.uint(8);
    m.publish_time_ns = c.uint(8);
    if (!c.ok) return false;
    m.data = body + c.at;
    m.size = n - c.at;
    stop = !v.on_message(m);
  }
  return true;
}

}  // namespace

bool read_mcap(const std::string& path, McapVisitor& visitor, std::string& error) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) {
    error = "cannot open " + path;
    return false;
  }
  std::uint8_t magic[8];
  if (std::fread(magic, 1, 8, f.get()) != 8 || std::memcmp(magic, kMagic, 8) != 0) {
    error = path + " is not an MCAP file (no magic)";
    return false;
  }
  std::vector<std::uint8_t> body;
  for (;;) {
    std::uint8_t head[9];
    if (std::fread(head, 1, 9, f.get()) != 9) {
      error = path + " ends in the middle of a record (cut short?)";
      return false;
    }
    Cursor hc{head + 1, 8};
    const std::uint64_t len = hc.uint(8);
    if (len > kMaxRecord) {
      error = path + ": a record of " + std::to_string(len) + " bytes (damaged)";
      return false;
    }
    body.resize(static_cast<std::size_t>(len));
    if (len > 0 && std::fread(body.data(), 1, body.size(), f.get()) != body.size()) {
      error = path + " ends in the middle of a record (cut short?)";
      return false;
    }
    if (head[0] == kOpFooter) break;  // the summary repeats what the data section had
    bool stop = false;
    if (head[0] == kOpChunk) {
      Cursor c{body.data(), body.size()};
      c.uint(8);  // start time
      c.uint(8);  // end time
      const std::uint64_t size = c.uint(8);
      const std::uint32_t crc = static_cast<std::uint32_t>(c.uint(4));
      const std::string compression = c.str();
      const std::uint64_t records_len = c.uint(8);
      if (!c.ok || records_len != size || records_len > body.size() - c.at) {
        error = path + ": a damaged chunk header";
        return false;
      }
      if (!compression.empty()) {
        error = path + ": a " + compression + "-compressed chunk (this reader takes uncompressed files, as ours are)";
        return false;
      }
      const std::uint8_t* rec = body.data() + c.at;
      protocol::Crc32 sum;
      sum.add(rec, static_cast<std::size_t>(records_len));
      if (crc != 0 && sum.value() != crc) {
        error = path + ": a chunk's CRC does not match (damaged)";
        return false;
      }
      for (std::size_t at = 0; at < records_len && !stop;) {
        Cursor r{rec + at, static_cast<std::size_t>(records_len) - at};
        const std::uint8_t op = static_cast<std::uint8_t>(r.uint(1));
        const std::uint64_t n = r.uint(8);
        if (!r.ok || n > records_len - at - 9) {
          error = path + ": a damaged record inside a chunk";
          return false;
        }
        if (!visit(op, rec + at + 9, static_cast<std::size_t>(n), visitor, stop)) {
          error = path + ": a damaged channel or message record";
          return false;
        }
        at += 9 + static_cast<std::size_t>(n);
      }
    } else if (!visit(head[0], body.data(), body.size(), visitor, stop)) {
      error = path + ": a damaged channel or message record";
      return false;
    }
    if (stop) return true;
  }
  return true;
}

}  // namespace stewart::record
