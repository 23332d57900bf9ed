// Signed commands on the link (ARCHITECTURE.md 11), after MAVLink 2's message signing and
// stronger than it: a command payload (link_messages.hpp) is followed by a 24-byte trailer
//
//   u8 key_id | u8 sender (0-15) | u48 stamp, little-endian | tag[16]
//
// tag = the first 16 bytes of HMAC-SHA256(key, every payload byte before the tag), so the
// header, the body, the key id, the sender and the stamp are all covered. MAVLink signs with
// a 48-bit truncation of SHA-256(key || message); a keyed HMAC with 128 bits leaves neither
// length extension nor a tag short enough to guess.
//
// The stamp must increase per sender: the host's clock in 10 us units since 2015-01-01 UTC
// (MAVLink's unit), or any counter that only grows. A command is refused when
//   - its key id is not the platform's key        unknown_key
//   - its sender is beyond kSenders               bad_sender
//   - its tag does not match                      bad_signature
//   - its stamp is not above that sender's last   replayed
//   - its stamp lies more than kStaleWindow behind the platform's notion of now, which is
//     the newest stamp accepted from anyone, advanced by the firmware's own clock since
//                                                 stale
// and nothing else happens (the caller answers and counts). The newest accepted stamp is
// persisted with the key (runtime/param_store.hpp) so that after a reboot everything older
// stays refused.
#pragma once

#include <cstddef>
#include <cstdint>

#include "protocol/sha256.hpp"

namespace stewart::protocol {

inline constexpr std::size_t kKeySize = 32;
inline constexpr std::size_t kTagSize = 16;
inline constexpr std::size_t kSignatureSize = 1 + 1 + 6 + kTagSize;
inline constexpr int kSenders = 16;
inline constexpr std::uint64_t kStampMax = (std::uint64_t{1} << 48) - 1U;
inline constexpr std::uint64_t kStampPerMs = 100;                 // 10 us units
inline constexpr std::uint64_t kStaleWindow = 60000U * kStampPerMs;  // 60 s, as MAVLink

// Appends the trailer to the `n`-byte payload in `buf` (of `size` bytes), signed with
// `key`; returns the new length, or 0 if it does not fit, the sender is out of range or the
// stamp has more than 48 bits.
std::size_t sign_payload(std::uint8_t* buf, std::size_t n, std::size_t size, const HmacSha256& key,
                         std::uint8_t key_id, std::uint8_t sender, std::uint64_t stamp) noexcept;

enum class AuthResult : std::uint8_t { ok, no_key, unknown_key, bad_sender, bad_signature, replayed, stale };
const char* to_string(AuthResult r) noexcept;

class CommandAuthenticator {
 public:
  // A new key forgets every sender's stamps, but not the newest stamp `high_water`.
  void set_key(std::uint8_t key_id, const std::uint8_t (&key)[kKeySize], std::uint64_t high_water) noexcept;
  bool has_key() const noexcept { return has_key_; }
  std::uint8_t key_id() const noexcept { return key_id_; }

  // `p`, `n`: a whole signed payload (trailer included); `now_ms`: the firmware's clock.
  // On ok the sender's stamp is recorded.
  AuthResult verify(const std::uint8_t* p, std::size_t n, std::uint32_t now_ms) noexcept;

  // The newest stamp accepted (or loaded), to persist.
  std::uint64_t high_water() const noexcept { return newest_; }
  std::uint8_t last_sender() const noexcept { return last_sender_; }

 private:
  HmacSha256 mac_{};
  bool has_key_ = false;
  std::uint8_t key_id_ = 0;
  std::uint8_t last_sender_ = 0;
  std::uint64_t last_[kSenders] = {};
  std::uint64_t newest_ = 0;      // the newest stamp accepted (or loaded)
  // The platform's clock in stamps: anchor_ at anchor_ms_, running on with the firmware's
  // milliseconds. Set by the first command accepted in this boot, moved on by any stamp
  // ahead of it.
  std::uint64_t anchor_ = 0;
  std::uint32_t anchor_ms_ = 0;
  bool clock_known_ = false;
};

}  // namespace stewart::protocol
