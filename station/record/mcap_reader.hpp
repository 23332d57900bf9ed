// Reads an MCAP file front to back (https://mcap.dev/spec), for replaying recordings: the
// channels as they are declared and every message in file order, inside chunks or not.
// Checks the magic at both ends and each chunk's CRC; compressed chunks (another writer's
// lz4 or zstd) are refused with a clear error, since our writer never makes them.
// Memory: one chunk at a time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace stewart::record {

struct McapChannel {
  std::uint16_t id;
  std::string topic;
  std::string message_encoding;
  std::uint16_t schema_id;
};

struct McapMessage {
  std::uint16_t channel_id;
  std::uint32_t sequence;
  std::uint64_t log_time_ns;
  std::uint64_t publish_time_ns;
  const std::uint8_t* data;
  std::size_t size;
};

class McapVisitor {
 public:
  virtual ~McapVisitor() = default;
  virtual void on_channel(const McapChannel& c) = 0;
  // False stops the reading (read_mcap then returns true: a stop is not an error).
  virtual bool on_message(const McapMessage& m) = 0;
};

// False with `error` when the file is not MCAP, is cut short, or a chunk is damaged; what
// was visited before stays visited.
bool read_mcap(const std::string& path, McapVisitor& visitor, std::string& error);

}  // namespace stewart::record
