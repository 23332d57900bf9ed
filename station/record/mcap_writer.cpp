#include "record/mcap_writer.hpp"

#include <cerrno>
#include <cstring>

namespace stewart::record {
namespace {

constexpr char kMagic[8] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};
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

void u8(std::string& s, std::uint8_t v) { s.push_back(static_cast<char>(v)); }
void u16(std::string& s, std::uint16_t v) {
  for (int i = 0; i < 2; ++i) u8(s, static_cast<std::uint8_t>(v >> (8 * i)));
}
void u32(std::string& s, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) u8(s, static_cast<std::uint8_t>(v >> (8 * i)));
}
void u64(std::string& s, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) u8(s, static_cast<std::uint8_t>(v >> (8 * i)));
}
void str(std::string& s, const std::string& v) {
  u32(s, static_cast<std::uint32_t>(v.size()));
  s += v;
}
// <opcode><u64 length><content>
std::string record(std::uint8_t op, const std::string& content) {
  std::string r;
  u8(r, op);
  u64(r, content.size());
  return r + content;
}
std::uint32_t crc_of(const std::string& s) {
  protocol::Crc32 c;
  c.add(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
  return c.value();
}

}  // namespace

McapWriter::~McapWriter() {
  if (file_ != nullptr) close();
}

bool McapWriter::open(const std::string& path, const std::string& profile, const std::string& library,
                      std::size_t chunk_bytes) {
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) {
    error_ = "cannot write " + path + ": " + std::strerror(errno);
    return false;
  }
  chunk_bytes_ = chunk_bytes;
  emit(std::string(kMagic, sizeof kMagic));
  std::string h;
  str(h, profile);
  str(h, library);
  emit(record(kHeader, h));
  return error_.empty();
}

void McapWriter::emit(const std::string& bytes) {
  if (file_ == nullptr || !error_.empty()) return;
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    error_ = std::string("write failed: ") + std::strerror(errno);
    return;
  }
  crc_.add(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  offset_ += bytes.size();
}

std::string McapWriter::schema_record(const Schema& s) const {
  std::string c;
  u16(c, s.id);
  str(c, s.name);
  str(c, s.encoding);
  str(c, s.data);  // uint32 length-prefixed bytes: the same layout as a string
  return record(kSchema, c);
}

std::string McapWriter::channel_record(const Channel& ch) const {
  std::string c;
  u16(c, ch.id);
  u16(c, ch.schema_id);
  str(c, ch.topic);
  str(c, ch.encoding);
  std::string map;
  for (const auto& [k, v] : ch.metadata) {
    str(map, k);
    str(map, v);
  }
  str(c, map);  // Map: uint32 byte length, then the entries
  return record(kChannel, c);
}

std::uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
  if (file_ == nullptr || schemas_.size() >= 0xFFFE) return 0;
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);
  schemas_.push_back(Schema{id, name, encoding, data});
  schema_in_file_.push_back(false);
  return id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, const std::string& topic,
                                      const std::string& message_encoding,
                                      const std::map<std::string, std::string>& metadata) {
  if (file_ == nullptr || schema_id > schemas_.size() || channels_.size() >= 0xFFFE) return 0;
  const auto id = static_cast<std::uint16_t>(channels_.size() + 1);
  channels_.push_back(Channel{id, schema_id, topic, message_encoding, metadata});
  return id;
}

bool McapWriter::write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                       std::uint64_t publish_time_ns, const std::uint8_t* data, std::size_t n) {
  // Refused, and nothing written: the file stays valid (error() is for failed writes).
  if (file_ == nullptr || channel_id == 0 || channel_id > channels_.size() || (data == nullptr && n > 0)) return false;
  Channel& ch = channels_[channel_id - 1U];
  // Its schema and channel records before its first message, in the same chunk.
  if (!ch.in_file) {
    if (ch.schema_id != 0 && !schema_in_file_[ch.schema_id - 1U]) {
      chunk_ += schema_record(schemas_[ch.schema_id - 1U]);
      schema_in_file_[ch.schema_id - 1U] = true;
    }
    chunk_ += channel_record(ch);
    ch.in_file = true;
  }
  std::string m;
  u16(m, channel_id);
  u32(m, sequence);
  u64(m, log_time_ns);
  u64(m, publish_time_ns);
  m.append(reinterpret_cast<const char*>(data), n);
  chunk_index_[channel_id].emplace_back(log_time_ns, chunk_.size());
  chunk_ += record(kMessage, m);
  if (!chunk_has_messages_ || log_time_ns < chunk_start_) chunk_start_ = log_time_ns;
  if (!chunk_has_messages_ || log_time_ns > chunk_end_) chunk_end_ = log_time_ns;
  if (message_count_ == 0 || log_time_ns < start_time_) start_time_ = log_time_ns;
  if (message_count_ == 0 || log_time_ns > end_time_) end_time_ = log_time_ns;
  chunk_has_messages_ = true;
  ++message_count_;
  ++channel_counts_[channel_id];
  if (chunk_.size() >= chunk_bytes_) return flush_chunk();
  return error_.empty();
}

bool McapWriter::flush_chunk() {
  if (chunk_.empty()) return error_.empty();
  ChunkIndex ix{};
  ix.start_time = chunk_has_messages_ ? chunk_start_ : 0;
  ix.end_time = chunk_has_messages_ ? chunk_end_ : 0;
  ix.offset = offset_;
  ix.size = chunk_.size();
  std::string c;
  u64(c, ix.start_time);
  u64(c, ix.end_time);
  u64(c, chunk_.size());
  u32(c, crc_of(chunk_));
  str(c, "");  // no compression
  u64(c, chunk_.size());
  c += chunk_;
  const std::string rec = record(kChunk, c);
  ix.length = rec.size();
  emit(rec);
  const std::uint64_t index_start = offset_;
  for (const auto& [channel, entries] : chunk_index_) {
    std::string mi;
    u16(mi, channel);
    u32(mi, static_cast<std::uint32_t>(entries.size() * 16U));
    for (const auto& [time, at] : entries) {
      u64(mi, time);
      u64(mi, at);
    }
    ix.index_offsets[channel] = offset_;
    emit(record(kMessageIndex, mi));
  }
  ix.index_length = offset_ - index_start;
  chunk_indexes_.push_back(ix);
  chunk_.clear();
  chunk_index_.clear();
  chunk_has_messages_ = false;
  return error_.empty();
}

bool McapWriter::close() {
  if (file_ == nullptr) return false;
  flush_chunk();
  std::string de;
  u32(de, crc_.value());  // every byte before the Data End record
  emit(record(kDataEnd, de));

  // Summary, grouped by opcode; the summary CRC runs from here through the footer's fields.
  const std::uint64_t summary_start = offset_;
  crc_ = protocol::Crc32{};
  struct Group {
    std::uint8_t op;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  const auto group = [&](std::uint8_t op, const std::vector<std::string>& records) {
    if (records.empty()) return;
    const std::uint64_t start = offset_;
    for (const std::string& r : records) emit(r);
    groups.push_back(Group{op, start, offset_ - start});
  };
  std::vector<std::string> recs;
  for (const Schema& s : schemas_) recs.push_back(schema_record(s));
  group(kSchema, recs);
  recs.clear();
  for (const Channel& ch : channels_) recs.push_back(channel_record(ch));
  group(kChannel, recs);
  {
    std::string st;
    u64(st, message_count_);
    u16(st, static_cast<std::uint16_t>(schemas_.size()));
    u32(st, static_cast<std::uint32_t>(channels_.size()));
    u32(st, 0);  // attachments
    u32(st, 0);  // metadata
    u32(st, static_cast<std::uint32_t>(chunk_indexes_.size()));
    u64(st, message_count_ > 0 ? start_time_ : 0);
    u64(st, message_count_ > 0 ? end_time_ : 0);
    std::string counts;
    for (const auto& [channel, n] : channel_counts_) {
      u16(counts, channel);
      u64(counts, n);
    }
    str(st, counts);
    group(kStatistics, {record(kStatistics, st)});
  }
  recs.clear();
  for (const ChunkIndex& ix : chunk_indexes_) {
    std::string ci;
    u64(ci, ix.start_time);
    u64(ci, ix.end_time);
    u64(ci, ix.offset);
    u64(ci, ix.length);
    std::string offsets;
    for (const auto& [channel, at] : ix.index_offsets) {
      u16(offsets, channel);
      u64(offsets, at);
    }
    str(ci, offsets);
    u64(ci, ix.index_length);
    str(ci, "");
    u64(ci, ix.size);  // compressed size: the same, uncompressed
    u64(ci, ix.size);
    recs.push_back(record(kChunkIndex, ci));
  }
  group(kChunkIndex, recs);
  const std::uint64_t summary_offset_start = offset_;
  for (const Group& g : groups) {
    std::string so;
    u8(so, g.op);
    u64(so, g.start);
    u64(so, g.length);
    emit(record(kSummaryOffset, so));
  }
  std::string footer;
  u8(footer, kFooter);
  u64(footer, 8 + 8 + 4);
  u64(footer, summary_start);
  u64(footer, groups.empty() ? 0 : summary_offset_start);
  emit(footer);
  std::string tail;
  u32(tail, crc_.value());
  emit(tail);
  emit(std::string(kMagic, sizeof kMagic));
  const bool ok = error_.empty() && std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok && error_.empty()) error_ = std::string("close failed: ") + std::strerror(errno);
  return ok;
}

}  // namespace stewart::record
