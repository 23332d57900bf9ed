// The HFI-A9 IMU's serial frames (docs/hardware.md), little endian:
//   0-2   AA 55 LEN            LEN = 0x2C (49-byte frame) or 0x14 (25-byte frame)
//   3-6   unused
//   7-10  u32 time stamp
//   11..  float32: 0x2C gyro xyz (rad/s), accel xyz (g), mag xyz; 0x14 roll pitch yaw (deg)
//   last  CRC-16/MODBUS over byte 2 up to the end of the payload, low byte first
// The decoder takes bytes one at a time or in chunks of any size, resynchronises after
// garbage or a bad CRC (rescanning from the byte after the false start, so a frame hidden
// inside a broken one is still found), and never reads outside its 49-byte buffer.
#pragma once

#include <cstddef>
#include <cstdint>

#include "protocol/stream_decoder.hpp"

namespace stewart::protocol {

struct HfiFrame {
  enum class Type : std::uint8_t { gyro_accel_mag, euler };
  Type type;
  std::uint32_t stamp;
  float value[9];  // gyro_accel_mag: gyro[3], accel[3], mag[3]; euler: roll, pitch, yaw, 0...
};

struct HfiCounters {
  std::uint32_t frames = 0;
  std::uint32_t crc_errors = 0;
  std::uint32_t bytes_skipped = 0;  // bytes that were not part of any good frame
};

inline constexpr std::size_t kHfiLongFrame = 49;   // LEN 0x2C
inline constexpr std::size_t kHfiShortFrame = 25;  // LEN 0x14

// push / poll / feed: see stream_decoder.hpp.
class HfiA9Decoder : public StreamDecoder<HfiA9Decoder, HfiFrame, kHfiLongFrame> {
 public:
  const HfiCounters& counters() const noexcept { return counters_; }

 private:
  friend class StreamDecoder<HfiA9Decoder, HfiFrame, kHfiLongFrame>;
  bool scan(HfiFrame& out) noexcept;
  void skip_one() noexcept;
  HfiCounters counters_;
};

// Writes a frame as the IMU would (for the simulator and the tests). Returns the length
// written (25 or 49), or 0 if `size` is too small.
std::size_t encode_hfi_frame(const HfiFrame& f, std::uint8_t* out, std::size_t size) noexcept;

}  // namespace stewart::protocol
