// An MCAP writer (https://mcap.dev/spec, major version 0): the recordings of stewartctl and
// stewart_sim, which Foxglove opens indexed. Ours, because Debian has no package of the
// MCAP library; it writes what an indexed reader needs and nothing more:
//
//   magic, Header
//   data section: Chunks (uncompressed) holding the Schema and Channel records before the
//                 first message that uses them, then the messages; each Chunk followed by
//                 one Message Index per channel in it; Data End with the data section's CRC
//   summary: every Schema, every Channel, Statistics, every Chunk Index (grouped by
//            opcode), then one Summary Offset per group
//   Footer with the summary's CRC, magic
//
// Times are nanoseconds; the caller chooses the epoch (the firmware's time for publish
// time, the host's for log time). Host code: files and the standard library.
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "protocol/crc32.hpp"

namespace stewart::record {

class McapWriter {
 public:
  McapWriter() = default;
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // `chunk_bytes`: a chunk is closed once its records reach this size.
  bool open(const std::string& path, const std::string& profile, const std::string& library,
            std::size_t chunk_bytes = 1U << 20);
  // Ids from 1 up; 0 when the writer is not open.
  std::uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata = {});
  // False for an unknown channel or a closed writer (nothing written), or when the file
  // could not be written (error()).
  bool write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
             const std::uint8_t* data, std::size_t n);
  bool write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
             const std::string& data) {
    return write(channel_id, sequence, log_time_ns, publish_time_ns, reinterpret_cast<const std::uint8_t*>(data.data()),
                 data.size());
  }
  // Writes the rest of the file and closes it; false (with error()) if a write failed.
  bool close();

  const std::string& error() const { return error_; }
  std::uint64_t messages() const { return message_count_; }

 private:
  struct Schema {
    std::uint16_t id;
    std::string name, encoding, data;
  };
  struct Channel {
    std::uint16_t id, schema_id;
    std::string topic, encoding;
    std::map<std::string, std::string> metadata;
    bool in_file = false;  // written into a chunk already
  };
  struct ChunkIndex {
    std::uint64_t start_time, end_time, offset, length;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
    std::uint64_t index_length, size;
  };

  void emit(const std::string& bytes);  // to the file, counted into the running CRC
  bool flush_chunk();
  std::string schema_record(const Schema& s) const;
  std::string channel_record(const Channel& c) const;

  std::FILE* file_ = nullptr;
  std::string error_;
  std::size_t chunk_bytes_ = 0;
  std::uint64_t offset_ = 0;  // bytes written so far
  protocol::Crc32 crc_;       // of every byte written (the data section's, then reset)
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::vector<bool> schema_in_file_;
  // The open chunk: its records, its time range, and per channel (log time, offset) pairs.
  std::string chunk_;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  bool chunk_has_messages_ = false;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::vector<ChunkIndex> chunk_indexes_;
  std::uint64_t message_count_ = 0, start_time_ = 0, end_time_ = 0;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
};

}  // namespace stewart::record
