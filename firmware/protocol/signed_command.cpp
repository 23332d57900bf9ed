#include "protocol/signed_command.hpp"

#include "protocol/bytes.hpp"

namespace stewart::protocol {

LinkDecode decode_link_command(const std::uint8_t* p, std::size_t n, Command& out, bool& is_signed) noexcept {
  is_signed = n >= kSignatureSize && decode_command(p, n - kSignatureSize, out) == LinkDecode::ok;
  if (is_signed) return LinkDecode::ok;
  const LinkDecode d = decode_command(p, n, out);
  if (d != LinkDecode::ok) {
    out = Command{};
    out.type = n >= 1 ? static_cast<MsgType>(p[0]) : MsgType::arm;
    out.seq = static_cast<std::uint16_t>(n >= 4 ? (p[2] | (p[3] << 8)) : 0);
  }
  return d;
}

namespace {

// Offsets in the trailer.
constexpr std::size_t kSessionAt = 2;
constexpr std::size_t kStampAt = 6;
constexpr std::size_t kTagAt = 12;
static_assert(kTagAt + kTagSize == kSignatureSize, "trailer layout");

std::uint64_t read_u48(const std::uint8_t* p) noexcept {
  std::uint64_t v = 0;
  for (int i = 0; i < 6; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}

}  // namespace

const char* to_string(AuthResult r) noexcept {
  switch (r) {
    case AuthResult::ok: return "ok";
    case AuthResult::no_key: return "no_key";
    case AuthResult::unknown_key: return "unknown_key";
    case AuthResult::bad_sender: return "bad_sender";
    case AuthResult::bad_signature: return "bad_signature";
    case AuthResult::other_session: return "other_session";
    case AuthResult::session_unsaved: return "session_unsaved";
    case AuthResult::replayed: return "replayed";
    case AuthResult::stale: return "stale";
  }
  return "unknown";
}

std::size_t sign_payload(std::uint8_t* buf, std::size_t n, std::size_t size, const HmacSha256& key, std::uint8_t key_id,
                         std::uint8_t sender, std::uint32_t session, std::uint64_t stamp) noexcept {
  if (buf == nullptr || size < n || size - n < kSignatureSize || sender >= kSenders || stamp > kStampMax) {
    return 0;
  }
  std::uint8_t* t = buf + n;
  t[0] = key_id;
  t[1] = sender;
  ByteWriter(t + kSessionAt).u32(session);
  for (std::size_t i = 0; i < 6; ++i) t[kStampAt + i] = static_cast<std::uint8_t>(stamp >> (8 * i));
  HmacSha256 mac = key;
  mac.begin();
  mac.update(buf, n + kTagAt);
  std::uint8_t full[kSha256Size];
  mac.finish(full);
  for (std::size_t i = 0; i < kTagSize; ++i) t[kTagAt + i] = full[i];
  return n + kSignatureSize;
}

std::uint32_t derive_session(const HmacSha256& key, std::uint64_t salt, std::uint32_t boot) noexcept {
  static constexpr std::uint8_t kLabel[] = {'s', 't', 'e', 'w', 'a', 'r', 't', ' ', 'b', 'o',
                                            'o', 't', ' ', 's', 'e', 's', 's', 'i', 'o', 'n'};
  std::uint8_t input[sizeof kLabel + 8 + 4];
  ByteWriter w(input);
  w.bytes(kLabel, sizeof kLabel);
  w.u64(salt);
  w.u32(boot);
  HmacSha256 mac = key;
  mac.begin();
  mac.update(input, w.size());
  std::uint8_t full[kSha256Size];
  mac.finish(full);
  return ByteReader(full).u32();
}

void CommandAuthenticator::set_key(std::uint8_t key_id, const std::uint8_t (&key)[kKeySize],
                                   std::uint64_t high_water) noexcept {
  mac_.set_key(key, kKeySize);
  has_key_ = true;
  key_id_ = key_id;
  for (std::uint64_t& s : last_) s = high_water;
  newest_ = high_water;
  anchor_ = high_water;
  clock_known_ = false;
  session_ = 0;
  session_stored_ = false;
}

void CommandAuthenticator::start_session(std::uint64_t salt, std::uint32_t boot) noexcept {
  session_ = has_key_ ? derive_session(mac_, salt, boot) : 0U;
  session_stored_ = false;
}

AuthResult CommandAuthenticator::verify(const std::uint8_t* p, std::size_t n, std::uint32_t now_ms) noexcept {
  if (!has_key_) return AuthResult::no_key;
  if (p == nullptr || n < kSignatureSize) return AuthResult::bad_signature;
  const std::uint8_t* t = p + n - kSignatureSize;
  if (t[0] != key_id_) return AuthResult::unknown_key;
  const std::uint8_t sender = t[1];
  if (sender >= kSenders) return AuthResult::bad_sender;
  mac_.begin();
  mac_.update(p, n - kTagSize);
  std::uint8_t full[kSha256Size];
  mac_.finish(full);
  if (!equal_constant_time(full, t + kTagAt, kTagSize)) return AuthResult::bad_signature;
  if (ByteReader(t + kSessionAt).u32() != session_) return AuthResult::other_session;
  const std::uint64_t stamp = read_u48(t + kStampAt);
  if (stamp <= last_[sender]) return AuthResult::replayed;
  // The platform's now: before any command of this boot, the stored high-water stamp.
  std::uint64_t now = anchor_;
  if (clock_known_) now += static_cast<std::uint64_t>(now_ms - anchor_ms_) * kStampPerMs;
  if (stamp + kStaleWindow < now) return AuthResult::stale;
  // Last: a command of this session, fine in every other respect, waits for the store.
  if (!session_stored_) return AuthResult::session_unsaved;
  last_[sender] = stamp;
  last_sender_ = sender;
  if (stamp > newest_) newest_ = stamp;
  if (stamp >= now || !clock_known_) {
    anchor_ = stamp;
    anchor_ms_ = now_ms;
    clock_known_ = true;
  }
  return AuthResult::ok;
}

}  // namespace stewart::protocol
