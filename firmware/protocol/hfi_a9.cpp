#include "protocol/hfi_a9.hpp"

#include <cstring>

#include "protocol/crc16.hpp"

namespace stewart::protocol {
namespace {

constexpr std::uint8_t kSync0 = 0xAA;
constexpr std::uint8_t kSync1 = 0x55;
constexpr std::uint8_t kLenLong = 0x2C;
constexpr std::uint8_t kLenShort = 0x14;
constexpr std::size_t kStampAt = 7;
constexpr std::size_t kDataAt = 11;
constexpr std::size_t kCrcFrom = 2;  // CRC covers byte 2 up to the end of the payload

std::uint32_t u32_le(const std::uint8_t* p) noexcept {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
void put_u32_le(std::uint8_t* p, std::uint32_t v) noexcept {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>((v >> (8 * i)) & 0xFFU);
}
float f32_le(const std::uint8_t* p) noexcept {
  const std::uint32_t bits = u32_le(p);
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

std::size_t frame_length(std::uint8_t len_byte) noexcept {
  return len_byte == kLenLong ? kHfiLongFrame : (len_byte == kLenShort ? kHfiShortFrame : 0);
}

}  // namespace

void HfiA9Decoder::skip_one() noexcept {
  ++counters_.bytes_skipped;
  window_.drop(1);
}

// Looks at the buffer from its start: drops bytes that cannot start a frame, and returns
// a frame if a complete one with a good CRC sits at the front.
bool HfiA9Decoder::scan(HfiFrame& out) noexcept {
  const ByteWindow<kHfiLongFrame>& w = window_;
  while (w.size() > 0) {  // each pass drops at least one byte or returns
    if (w[0] != kSync0 || (w.size() >= 2 && w[1] != kSync1) || (w.size() >= 3 && frame_length(w[2]) == 0)) {
      skip_one();
      continue;
    }
    if (w.size() < 3) return false;
    const std::size_t total = frame_length(w[2]);
    if (w.size() < total) return false;
    const std::uint8_t* f = w.data();
    const std::uint16_t want = static_cast<std::uint16_t>(f[total - 2] | (f[total - 1] << 8));
    if (crc16_modbus(f + kCrcFrom, total - 2 - kCrcFrom) != want) {
      ++counters_.crc_errors;
      skip_one();  // rescan from the next byte: a real frame may start inside this one
      continue;
    }
    out.type = total == kHfiLongFrame ? HfiFrame::Type::gyro_accel_mag : HfiFrame::Type::euler;
    out.stamp = u32_le(f + kStampAt);
    const std::size_t values = total == kHfiLongFrame ? 9 : 3;
    for (std::size_t i = 0; i < 9; ++i) out.value[i] = i < values ? f32_le(f + kDataAt + 4 * i) : 0.0F;
    ++counters_.frames;
    window_.drop(total);
    return true;
  }
  return false;
}

std::size_t encode_hfi_frame(const HfiFrame& f, std::uint8_t* out, std::size_t size) noexcept {
  const bool long_frame = f.type == HfiFrame::Type::gyro_accel_mag;
  const std::size_t total = long_frame ? kHfiLongFrame : kHfiShortFrame;
  if (out == nullptr || size < total) return 0;
  std::memset(out, 0, total);
  out[0] = kSync0;
  out[1] = kSync1;
  out[2] = long_frame ? kLenLong : kLenShort;
  put_u32_le(out + kStampAt, f.stamp);
  const std::size_t values = long_frame ? 9 : 3;
  for (std::size_t i = 0; i < values; ++i) {
    std::uint32_t bits;
    std::memcpy(&bits, &f.value[i], sizeof bits);
    put_u32_le(out + kDataAt + 4 * i, bits);
  }
  const std::uint16_t crc = crc16_modbus(out + kCrcFrom, total - 2 - kCrcFrom);
  out[total - 2] = static_cast<std::uint8_t>(crc & 0xFFU);
  out[total - 1] = static_cast<std::uint8_t>(crc >> 8);
  return total;
}

}  // namespace stewart::protocol
