#include "protocol/witmotion.hpp"

#include <cstring>

namespace stewart::protocol {
namespace {

constexpr std::uint8_t kSync = 0x55;
constexpr float kFullScale = 32768.0F;
constexpr float kAccelRangeG = 16.0F;
constexpr float kGyroRangeDegS = 2000.0F;
constexpr float kAngleRangeDeg = 180.0F;
constexpr float kTempScale = 100.0F;

std::uint8_t checksum(const std::uint8_t* p) noexcept {
  unsigned sum = 0;
  for (std::size_t i = 0; i + 1 < kWitPacket; ++i) sum += p[i];
  return static_cast<std::uint8_t>(sum & 0xFFU);
}

}  // namespace

void WitMotionDecoder::skip_one() noexcept {
  ++counters_.bytes_skipped;
  window_.drop(1);
}

bool WitMotionDecoder::scan(WitPacket& out) noexcept {
  const ByteWindow<kWitPacket>& w = window_;
  while (w.size() > 0) {
    if (w[0] != kSync) {
      skip_one();
      continue;
    }
    if (w.size() < kWitPacket) return false;
    const std::uint8_t* p = w.data();
    if (checksum(p) != p[kWitPacket - 1]) {
      ++counters_.checksum_errors;
      skip_one();
      continue;
    }
    const std::uint8_t type = p[1];
    if (type != 0x51 && type != 0x52 && type != 0x53) {
      ++counters_.unknown_types;
      window_.drop(kWitPacket);
      continue;
    }
    out.type = static_cast<WitPacket::Type>(type);
    for (int i = 0; i < 4; ++i) {
      const auto u = static_cast<std::uint16_t>(p[2 + 2 * i] | (p[3 + 2 * i] << 8));
      out.raw[i] = static_cast<std::int16_t>(u >= 0x8000U ? static_cast<int>(u) - 0x10000 : static_cast<int>(u));
    }
    const float range = type == 0x51 ? kAccelRangeG : (type == 0x52 ? kGyroRangeDegS : kAngleRangeDeg);
    for (int i = 0; i < 3; ++i) out.value[i] = static_cast<float>(out.raw[i]) / kFullScale * range;
    out.temp_c = type == 0x53 ? 0.0F : static_cast<float>(out.raw[3]) / kTempScale;
    ++counters_.packets;
    window_.drop(kWitPacket);
    return true;
  }
  return false;
}

std::size_t encode_wit_packet(std::uint8_t type, const std::int16_t (&raw)[4], std::uint8_t* out,
                              std::size_t size) noexcept {
  if (out == nullptr || size < kWitPacket) return 0;
  out[0] = kSync;
  out[1] = type;
  for (int i = 0; i < 4; ++i) {
    const auto u = static_cast<std::uint16_t>(raw[i]);
    out[2 + 2 * i] = static_cast<std::uint8_t>(u & 0xFFU);
    out[3 + 2 * i] = static_cast<std::uint8_t>(u >> 8);
  }
  out[kWitPacket - 1] = checksum(out);
  return kWitPacket;
}

}  // namespace stewart::protocol
