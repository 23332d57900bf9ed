// libFuzzer target for the signed-command path: any payload, as a link frame, to a
// firmware that holds a key. Nothing the fuzzer makes can carry a valid tag, so nothing may
// be accepted; each frame gets its one reply; no fault comes from link input. The input is
// also tried as the body of a genuinely signed command (the fuzzer's bytes after a real
// header and a valid trailer): whatever the firmware accepts that way is judged like any
// command, and must leave it without a fault and with its one reply.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "params/profile.hpp"
#include "protocol/link_frame.hpp"
#include "protocol/link_messages.hpp"
#include "protocol/signed_command.hpp"
#include "runtime/firmware.hpp"

using namespace stewart;
using namespace stewart::protocol;

namespace {
std::uint32_t fake_clock(void*) { return 0; }
constexpr std::uint8_t kKey[kKeySize] = {7,  7,  7,  7,  1,  2,  3,  4,  5,  6,  7,  8,  9,  10, 11, 12,
                                         13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28};

runtime::Firmware& keyed_firmware() {
  static runtime::Firmware* fw = [] {
    auto* f = new runtime::Firmware(params::kDefault, runtime::Clock{fake_clock, nullptr, 1});
    f->load_params(nullptr, 0);
    f->provision_key(1, kKey, 0x1234U);
    f->save_done(true);
    return f;
  }();
  return *fw;
}

std::size_t replies_in(runtime::Firmware& fw) {
  std::uint8_t out[kLinkMaxFrame * 4];
  const std::size_t got = fw.take_link_bytes(out, sizeof out);
  LinkDecoder d;
  std::size_t n = 0;
  d.feed(out, got, [&](const std::uint8_t* p, std::size_t len) {
    Reply r{};
    if (decode_reply(p, len, r) == LinkDecode::ok) ++n;
  });
  return n;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  runtime::Firmware& fw = keyed_firmware();
  if (size > kLinkMaxPayload) return 0;
  std::uint8_t frame[kLinkMaxFrame];
  const std::uint32_t accepted = fw.accepted_commands();
  fw.on_link_bytes(frame, encode_link_frame(data, size, frame, sizeof frame));
  if (fw.accepted_commands() != accepted) std::abort();  // a forgery got through
  if (replies_in(fw) != 1 || fw.faults() != 0U) std::abort();

  // The bytes as the body of a command that is genuinely signed (stamps always newer).
  static std::uint64_t stamp = 1;
  if (size >= 4) {
    std::uint8_t p[kLinkMaxPayload];
    std::memcpy(p, data, size);
    p[1] = kLinkVersion;
    HmacSha256 mac;
    mac.set_key(kKey, kKeySize);
    const std::size_t n = sign_payload(p, size, sizeof p, mac, 1, 0, fw.session(), ++stamp);
    if (n == 0) return 0;
    fw.on_link_bytes(frame, encode_link_frame(p, n, frame, sizeof frame));
    if (replies_in(fw) > 2 || fw.faults() != 0U) std::abort();  // a save is answered later
    std::size_t len = 0;
    if (fw.save_request(len) != nullptr) fw.save_done(false);
    replies_in(fw);
  }
  return 0;
}
