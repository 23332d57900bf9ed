// libFuzzer target: arbitrary bytes, fed in chunks whose sizes the input chooses, into the
// HFI-A9 decoder. Properties: no crash or UB (ASan, UBSan), the counters account for
// every byte, and every decoded frame re-encodes to bytes that decode to the same frame.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "protocol/hfi_a9.hpp"

using namespace stewart::protocol;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::size_t chunk = 1 + data[0] % 64;
  HfiA9Decoder d;
  std::size_t frame_bytes = 0;
  for (std::size_t at = 1; at < size; at += chunk) {
    const std::size_t n = size - at < chunk ? size - at : chunk;
    d.feed(data + at, n, [&frame_bytes](const HfiFrame& f) {
      std::uint8_t buf[kHfiLongFrame];
      const std::size_t len = encode_hfi_frame(f, buf, sizeof buf);
      if (len == 0) std::abort();
      frame_bytes += len;
      HfiA9Decoder again;
      bool seen = false;
      again.feed(buf, len, [&](const HfiFrame& g) {
        if (g.type != f.type || g.stamp != f.stamp || std::memcmp(g.value, f.value, sizeof g.value) != 0) std::abort();
        seen = true;
      });
      if (!seen) std::abort();
    });
  }
  // Bytes are either in a frame, skipped, or still buffered (at most one frame's worth).
  const std::size_t accounted = frame_bytes + d.counters().bytes_skipped;
  if (accounted > size - 1 || size - 1 - accounted > kHfiLongFrame) std::abort();
  return 0;
}
