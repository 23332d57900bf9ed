// libFuzzer target for the link messages: any payload into every decoder (commands, replies,
// telemetry, parameter pages and values, timing; no crash or UB); whatever a decoder accepts must
// re-encode to exactly the bytes it came from, and a Firmware fed the bytes as link frames
// must stay within its contract (a reply per frame, no fault from link input alone).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "params/profile.hpp"
#include "protocol/link_frame.hpp"
#include "protocol/link_messages.hpp"
#include "runtime/firmware.hpp"

using namespace stewart;
using namespace stewart::protocol;

namespace {
std::uint32_t fake_clock(void*) { return 0; }
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::uint8_t again[kLinkMaxPayload];
  Command c{};
  if (decode_command(data, size, c) == LinkDecode::ok) {
    const std::size_t n = encode_command(c, again, sizeof again);
    if (n != size || std::memcmp(again, data, n) != 0) std::abort();
  }
  Reply r{};
  if (decode_reply(data, size, r) == LinkDecode::ok) {
    const std::size_t n = encode_reply(r, again, sizeof again);
    if (n != size || std::memcmp(again, data, n) != 0) std::abort();
  }
  Telemetry t{};
  if (decode_telemetry(data, size, t) == LinkDecode::ok) {
    const std::size_t n = encode_telemetry(t, again, sizeof again);
    if (n != size || std::memcmp(again, data, n) != 0) std::abort();
  }
  ParamPage g{};
  if (decode_param_page(data, size, g) == LinkDecode::ok) {
    const std::size_t n = encode_param_page(g, again, sizeof again);
    if (n != size || std::memcmp(again, data, n) != 0) std::abort();
  }
  ParamValue v{};
  if (decode_param_value(data, size, v) == LinkDecode::ok) {
    const std::size_t n = encode_param_value(v, again, sizeof again);
    if (n != size || std::memcmp(again, data, n) != 0) std::abort();
  }
  Timing m{};
  if (decode_timing(data, size, m) == LinkDecode::ok) {
    const std::size_t n = encode_timing(m, again, sizeof again);
    if (n != size || std::memcmp(again, data, n) != 0) std::abort();
  }
  // The same bytes as one command frame to a firmware in BOOT: answered, nothing raised.
  // (Unsigned, it is refused before it is judged; fuzz_signed covers the signed path.)
  static runtime::Firmware* fw = new runtime::Firmware(params::kDefault, runtime::Clock{fake_clock, nullptr, 1});
  if (size <= kLinkMaxPayload) {
    std::uint8_t frame[kLinkMaxFrame];
    const std::size_t len = encode_link_frame(data, size, frame, sizeof frame);
    fw->on_link_bytes(frame, len);
    // A param_save is answered once the shell has written it: this one has no storage.
    if (std::size_t n = 0; fw->save_request(n) != nullptr) fw->save_done(false);
    std::uint8_t out[kLinkMaxFrame * 2];
    const std::size_t got = fw->take_link_bytes(out, sizeof out);
    if (got == 0 || fw->faults() != 0U) std::abort();
  }
  return 0;
}
