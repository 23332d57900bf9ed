// libFuzzer target for the link framing: arbitrary bytes into the decoder (no crash or UB,
// payloads within bounds), and the input itself as a payload through encode and decode.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "protocol/link_frame.hpp"

using namespace stewart::protocol;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  LinkDecoder d;
  d.feed(data, size, [](const std::uint8_t* p, std::size_t n) {
    if (n > kLinkMaxPayload || (n > 0 && p == nullptr)) std::abort();
  });
  const LinkCounters& c = d.counters();
  std::size_t zeros = 0;
  for (std::size_t i = 0; i < size; ++i) zeros += data[i] == 0 ? 1U : 0U;
  // Every delimiter ends exactly one outcome.
  if (c.frames + c.crc_errors + c.malformed + c.oversized + c.empty != zeros) std::abort();

  const std::size_t n = size < kLinkMaxPayload ? size : kLinkMaxPayload;
  std::uint8_t frame[kLinkMaxFrame];
  const std::size_t len = encode_link_frame(data, n, frame, sizeof frame);
  if (len == 0) std::abort();
  LinkDecoder again;
  bool seen = false;
  again.feed(frame, len, [&](const std::uint8_t* p, std::size_t m) {
    if (m != n || (n > 0 && std::memcmp(p, data, n) != 0)) std::abort();
    seen = true;
  });
  if (!seen) std::abort();
  return 0;
}
