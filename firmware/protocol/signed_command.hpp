// Signed commands on the link (docs/protocol.md, "Signed commands"), after MAVLink 2's
// message signing and stronger than it: a command payload (link_messages.hpp) is followed by
// a 28-byte trailer
//
//   u8 key_id | u8 sender (0-15) | u32 session | u48 stamp, little-endian | tag[16]
//
// tag = the first 16 bytes of HMAC-SHA256(key, every payload byte before the tag), so the
// header, the body, the key id, the sender, the session and the stamp are all covered.
// MAVLink signs with a 48-bit truncation of SHA-256(key || message); a keyed HMAC with 128
// bits leaves neither length extension nor a tag short enough to guess.
//
// The session is the platform's, one per boot: the first 4 bytes of
// HMAC-SHA256(key, "stewart boot session" | u64 salt | u32 boot), where the salt is the
// provisioner's random number, stored with the key, and boot counts the boots since, raised
// and stored before the boot takes its first command. So nothing signed in one boot verifies
// in another (a restart, a second platform with the same key, the same key provisioned
// again), and no one without the key can tell a future boot's session. Every reply carries
// the session; the host's signer signs for the one it last heard.
//
// The stamp must increase per sender: the host's clock in 10 us units since 2015-01-01 UTC
// (MAVLink's unit), or any counter that only grows. A command is refused when
//   - its key id is not the platform's key        unknown_key
//   - its sender is beyond kSenders               bad_sender
//   - its tag does not match                      bad_signature
//   - it is signed for another session            other_session
//   - its stamp is not above that sender's last   replayed
//   - its stamp lies more than kStaleWindow behind the platform's notion of now, which is
//     the newest stamp accepted from anyone, advanced by the firmware's own clock since
//                                                 stale
//   - this boot's session is not stored yet       session_unsaved
// and nothing else happens (the caller answers and counts).
#pragma once

#include <cstddef>
#include <cstdint>

#include "protocol/link_messages.hpp"
#include "protocol/sha256.hpp"

namespace stewart::protocol {

inline constexpr std::size_t kKeySize = 32;
inline constexpr std::size_t kTagSize = 16;
inline constexpr std::size_t kSignatureSize = 1 + 1 + 4 + 6 + kTagSize;
inline constexpr int kSenders = 16;
inline constexpr std::uint64_t kStampMax = (std::uint64_t{1} << 48) - 1U;
inline constexpr std::uint64_t kStampPerMs = 100;                    // 10 us units
inline constexpr std::uint64_t kStaleWindow = 60000U * kStampPerMs;  // 60 s, as MAVLink

// Appends the trailer to the `n`-byte payload in `buf` (of `size` bytes), signed with
// `key` for `session`; returns the new length, or 0 if it does not fit, the sender is out of
// range or the stamp has more than 48 bits.
std::size_t sign_payload(std::uint8_t* buf, std::size_t n, std::size_t size, const HmacSha256& key, std::uint8_t key_id,
                         std::uint8_t sender, std::uint32_t session, std::uint64_t stamp) noexcept;

// A command as the link carries it, signed or not: a signed one is a well-formed command
// followed by the trailer, and the two lengths of one type never coincide, so the length
// alone tells which it is (`is_signed`). A payload that is neither leaves in `out` what can be
// read of it (type and seq, for the nack) and returns why (nack_for names the reason).
LinkDecode decode_link_command(const std::uint8_t* p, std::size_t n, Command& out, bool& is_signed) noexcept;

// The session of boot `boot` of a key provisioned with `salt` (above).
std::uint32_t derive_session(const HmacSha256& key, std::uint64_t salt, std::uint32_t boot) noexcept;

enum class AuthResult : std::uint8_t {
  ok,
  no_key,
  unknown_key,
  bad_sender,
  bad_signature,
  other_session,
  replayed,
  stale,
  session_unsaved
};
const char* to_string(AuthResult r) noexcept;

class CommandAuthenticator {
 public:
  // A new key forgets every sender's stamps, but not the newest stamp `high_water`. Nothing
  // verifies until a session is started and stored.
  void set_key(std::uint8_t key_id, const std::uint8_t (&key)[kKeySize], std::uint64_t high_water) noexcept;
  bool has_key() const noexcept { return has_key_; }
  std::uint8_t key_id() const noexcept { return key_id_; }

  // This boot's session, from the stored salt and boot count; commands signed for it are
  // session_unsaved until session_stored() says the store holds that boot count.
  void start_session(std::uint64_t salt, std::uint32_t boot) noexcept;
  void session_stored() noexcept { session_stored_ = has_key_; }
  std::uint32_t session() const noexcept { return session_; }
  bool session_is_stored() const noexcept { return session_stored_; }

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
  std::uint32_t session_ = 0;
  bool session_stored_ = false;
  std::uint64_t last_[kSenders] = {};
  std::uint64_t newest_ = 0;  // the newest stamp accepted (or loaded)
  // The platform's clock in stamps: anchor_ at anchor_ms_, running on with the firmware's
  // milliseconds. Set by the first command accepted in this boot, moved on by any stamp
  // ahead of it.
  std::uint64_t anchor_ = 0;
  std::uint32_t anchor_ms_ = 0;
  bool clock_known_ = false;
};

}  // namespace stewart::protocol
