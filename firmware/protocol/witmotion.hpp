// WitMotion serial packets (the B6/B9 IMUs, docs/hardware.md): 11 bytes,
//   0x55, type, four int16 little endian, checksum = low byte of the sum of bytes 0-9.
//   0x51 accel  raw / 32768 * 16 g        0x52 gyro  raw / 32768 * 2000 deg/s
//   0x53 angle  raw / 32768 * 180 deg     the fourth int16 of accel and gyro: temp / 100 degC
// Other types with a good checksum are counted and passed over. Same streaming contract
// as the HFI-A9 decoder: any chunking, resynchronisation, no read past the 11-byte buffer.
#pragma once

#include <cstddef>
#include <cstdint>

#include "protocol/stream_decoder.hpp"

namespace stewart::protocol {

struct WitPacket {
  enum class Type : std::uint8_t { accel = 0x51, gyro = 0x52, angle = 0x53 };
  Type type;
  std::int16_t raw[4];
  // Converted: g, deg/s or deg; temperature in degC (accel and gyro only).
  float value[3];
  float temp_c;
};

struct WitCounters {
  std::uint32_t packets = 0;
  std::uint32_t checksum_errors = 0;
  std::uint32_t unknown_types = 0;  // good checksum, a type this decoder does not use
  std::uint32_t bytes_skipped = 0;
};

inline constexpr std::size_t kWitPacket = 11;

// push / poll / feed: see stream_decoder.hpp.
class WitMotionDecoder : public StreamDecoder<WitMotionDecoder, WitPacket, kWitPacket> {
 public:
  const WitCounters& counters() const noexcept { return counters_; }

 private:
  friend class StreamDecoder<WitMotionDecoder, WitPacket, kWitPacket>;
  bool scan(WitPacket& out) noexcept;
  void skip_one() noexcept;
  WitCounters counters_;
};

// Writes a packet of `type` with the four raw values; returns 11, or 0 if `size` < 11.
std::size_t encode_wit_packet(std::uint8_t type, const std::int16_t (&raw)[4], std::uint8_t* out,
                              std::size_t size) noexcept;

}  // namespace stewart::protocol
