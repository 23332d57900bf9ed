// libFuzzer target for the WitMotion decoder: no crash or UB, every byte accounted for,
// decoded packets re-encode to the same packet.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "protocol/witmotion.hpp"

using namespace stewart::protocol;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::size_t chunk = 1 + data[0] % 32;
  WitMotionDecoder d;
  std::size_t packet_bytes = 0;
  for (std::size_t at = 1; at < size; at += chunk) {
    const std::size_t n = size - at < chunk ? size - at : chunk;
    d.feed(data + at, n, [&packet_bytes](const WitPacket& p) {
      std::uint8_t buf[kWitPacket];
      if (encode_wit_packet(static_cast<std::uint8_t>(p.type), p.raw, buf, sizeof buf) != kWitPacket) std::abort();
      packet_bytes += kWitPacket;
      WitMotionDecoder again;
      bool seen = false;
      again.feed(buf, kWitPacket, [&](const WitPacket& q) {
        for (int i = 0; i < 4; ++i) {
          if (q.raw[i] != p.raw[i]) std::abort();
        }
        seen = q.type == p.type;
      });
      if (!seen) std::abort();
    });
  }
  const std::size_t accounted = packet_bytes + d.counters().bytes_skipped + kWitPacket * d.counters().unknown_types;
  if (accounted > size - 1 || size - 1 - accounted > kWitPacket) std::abort();
  return 0;
}
