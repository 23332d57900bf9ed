// The signed-command envelope: what is accepted, and each refusal with its own reason
// (a forged tag, a changed byte anywhere, another key, another boot's session, a replay, a
// stale stamp, a session not yet stored), per sender, across a key change and a reboot.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "protocol/link_messages.hpp"
#include "protocol/signed_command.hpp"

namespace stewart::protocol {
namespace {

struct Keyed {
  std::uint8_t key[kKeySize];
  HmacSha256 mac;
  explicit Keyed(std::uint8_t seed) {
    for (std::size_t i = 0; i < kKeySize; ++i) key[i] = static_cast<std::uint8_t>(seed + 31 * i);
    mac.set_key(key, kKeySize);
  }
};

constexpr std::uint64_t kSalt = 0x0123456789abcdefULL;

// The authenticator of a booted platform: the key, and boot `boot`'s session, stored.
void boot(CommandAuthenticator& a, const Keyed& k, std::uint8_t key_id, std::uint64_t high_water,
          std::uint32_t boot = 1, std::uint64_t salt = kSalt) {
  a.set_key(key_id, k.key, high_water);
  a.start_session(salt, boot);
  a.session_stored();
}

std::vector<std::uint8_t> signed_arm(const Keyed& k, std::uint8_t key_id, std::uint8_t sender, std::uint64_t stamp,
                                     std::uint32_t session, std::uint16_t seq = 1) {
  Command c{};
  c.type = MsgType::arm;
  c.seq = seq;
  std::vector<std::uint8_t> buf(64);
  const std::size_t n = encode_command(c, buf.data(), buf.size());
  buf.resize(sign_payload(buf.data(), n, buf.size(), k.mac, key_id, sender, session, stamp));
  return buf;
}

constexpr std::uint64_t kT0 = 0x0000012345678900ULL;  // some time in 2015's 10 us units

TEST(SignedCommand, TrailerLayout) {
  const Keyed k(1);
  const std::vector<std::uint8_t> p = signed_arm(k, 9, 3, 0x0000A1B2C3D4E5F6ULL, 0x11223344U);
  ASSERT_EQ(p.size(), message_size(MsgType::arm) + kSignatureSize);
  ASSERT_EQ(kSignatureSize, 28U);
  EXPECT_EQ(p[4], 9);
  EXPECT_EQ(p[5], 3);
  const std::uint8_t session[4] = {0x44, 0x33, 0x22, 0x11};
  for (int i = 0; i < 4; ++i) EXPECT_EQ(p[6 + i], session[i]) << i;
  const std::uint8_t stamp[6] = {0xF6, 0xE5, 0xD4, 0xC3, 0xB2, 0xA1};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(p[10 + i], stamp[i]) << i;
  // The tag is HMAC-SHA256 over everything before it, truncated.
  std::uint8_t full[kSha256Size];
  hmac_sha256(k.key, kKeySize, p.data(), p.size() - kTagSize, full);
  EXPECT_TRUE(equal_constant_time(full, p.data() + p.size() - kTagSize, kTagSize));
}

TEST(SignedCommand, SignRefusesWhatCannotBeSent) {
  const Keyed k(1);
  std::uint8_t buf[64] = {1, 2, 0, 0};
  EXPECT_EQ(sign_payload(buf, 4, 4 + kSignatureSize - 1, k.mac, 0, 0, 0, 1), 0U);
  EXPECT_EQ(sign_payload(buf, 4, sizeof buf, k.mac, 0, kSenders, 0, 1), 0U);
  EXPECT_EQ(sign_payload(buf, 4, sizeof buf, k.mac, 0, 0, 0, kStampMax + 1), 0U);
  EXPECT_EQ(sign_payload(nullptr, 4, sizeof buf, k.mac, 0, 0, 0, 1), 0U);
  EXPECT_EQ(sign_payload(buf, 4, sizeof buf, k.mac, 0, 0, 0, kStampMax), 4 + kSignatureSize);
}

TEST(SignedCommand, AcceptsOnlyTheRightKeyAndTag) {
  const Keyed k(1);
  CommandAuthenticator a;
  const std::uint32_t session = derive_session(k.mac, kSalt, 1);
  std::vector<std::uint8_t> p = signed_arm(k, 5, 0, kT0, session);
  EXPECT_EQ(a.verify(p.data(), p.size(), 0), AuthResult::no_key);
  boot(a, k, 5, 0);
  // Any changed byte: header, body, trailer or tag.
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::vector<std::uint8_t> bad = p;
    bad[i] ^= 0x01;
    const AuthResult r = a.verify(bad.data(), bad.size(), 0);
    EXPECT_NE(r, AuthResult::ok) << i;
    if (i == 4) {
      EXPECT_EQ(r, AuthResult::unknown_key);
    } else if (i != 5) {
      EXPECT_EQ(r, AuthResult::bad_signature) << i;
    }
  }
  // Signed with another key, or with the right one under another id.
  const Keyed other(2);
  const std::vector<std::uint8_t> forged = signed_arm(other, 5, 0, kT0, session);
  EXPECT_EQ(a.verify(forged.data(), forged.size(), 0), AuthResult::bad_signature);
  const std::vector<std::uint8_t> wrong_id = signed_arm(k, 6, 0, kT0, session);
  EXPECT_EQ(a.verify(wrong_id.data(), wrong_id.size(), 0), AuthResult::unknown_key);
  std::vector<std::uint8_t> sender = p;
  sender[5] = kSenders;
  EXPECT_EQ(a.verify(sender.data(), sender.size(), 0), AuthResult::bad_sender);
  EXPECT_EQ(a.verify(p.data(), kSignatureSize - 1, 0), AuthResult::bad_signature);
  EXPECT_EQ(a.verify(nullptr, 30, 0), AuthResult::bad_signature);
  // Nothing so far was accepted; the real one is.
  EXPECT_EQ(a.verify(p.data(), p.size(), 0), AuthResult::ok);
}

TEST(SignedCommand, ReplaysAreRefusedPerSender) {
  const Keyed k(1);
  CommandAuthenticator a;
  boot(a, k, 0, 0);
  const std::uint32_t s1 = a.session();
  const std::vector<std::uint8_t> first = signed_arm(k, 0, 1, kT0 + 10, s1);
  ASSERT_EQ(a.verify(first.data(), first.size(), 0), AuthResult::ok);
  EXPECT_EQ(a.verify(first.data(), first.size(), 1), AuthResult::replayed);
  const std::vector<std::uint8_t> older = signed_arm(k, 0, 1, kT0 + 9, s1);
  EXPECT_EQ(a.verify(older.data(), older.size(), 1), AuthResult::replayed);
  // Another sender keeps its own count: a stamp below sender 1's is fine for sender 2.
  const std::vector<std::uint8_t> other = signed_arm(k, 0, 2, kT0 + 5, s1);
  EXPECT_EQ(a.verify(other.data(), other.size(), 1), AuthResult::ok);
  EXPECT_EQ(a.last_sender(), 2);
  const std::vector<std::uint8_t> next = signed_arm(k, 0, 1, kT0 + 11, s1);
  EXPECT_EQ(a.verify(next.data(), next.size(), 2), AuthResult::ok);
  EXPECT_EQ(a.high_water(), kT0 + 11);
}

TEST(SignedCommand, StaleStampsAreRefusedAsTheClockRuns) {
  const Keyed k(1);
  CommandAuthenticator a;
  boot(a, k, 0, 0);
  const std::uint32_t s1 = a.session();
  const std::vector<std::uint8_t> p = signed_arm(k, 0, 0, kT0, s1);
  ASSERT_EQ(a.verify(p.data(), p.size(), 1000), AuthResult::ok);
  // A new sender 59 s behind is in the window, 61 s behind is not.
  const std::vector<std::uint8_t> in_window = signed_arm(k, 0, 1, kT0 - 59000 * kStampPerMs, s1);
  EXPECT_EQ(a.verify(in_window.data(), in_window.size(), 1000), AuthResult::ok);
  const std::vector<std::uint8_t> behind = signed_arm(k, 0, 2, kT0 - 61000 * kStampPerMs, s1);
  EXPECT_EQ(a.verify(behind.data(), behind.size(), 1000), AuthResult::stale);
  // The platform's clock runs on: 61 s later, a command stamped just after the last
  // accepted one was captured long ago.
  const std::vector<std::uint8_t> late = signed_arm(k, 0, 3, kT0 + 1, s1);
  EXPECT_EQ(a.verify(late.data(), late.size(), 1000 + 61000), AuthResult::stale);
  const std::vector<std::uint8_t> fresh = signed_arm(k, 0, 3, kT0 + 61000 * kStampPerMs, s1);
  EXPECT_EQ(a.verify(fresh.data(), fresh.size(), 1000 + 61000), AuthResult::ok);
}

TEST(SignedCommand, TheHighWaterMarkOutlivesAReboot) {
  const Keyed k(1);
  CommandAuthenticator before;
  boot(before, k, 0, 0);
  const std::uint32_t s1 = before.session();
  const std::vector<std::uint8_t> p = signed_arm(k, 0, 0, kT0, s1);
  ASSERT_EQ(before.verify(p.data(), p.size(), 0), AuthResult::ok);
  // After a reboot with the persisted mark, the captured command is a replay for every
  // sender, and so is anything older.
  CommandAuthenticator after;
  after.set_key(0, k.key, before.high_water());
  after.start_session(kSalt, 1);  // the same boot count (a store that never raised it)
  after.session_stored();
  EXPECT_EQ(after.verify(p.data(), p.size(), 0), AuthResult::replayed);
  const std::vector<std::uint8_t> as_other = signed_arm(k, 0, 7, kT0, s1);
  EXPECT_EQ(after.verify(as_other.data(), as_other.size(), 0), AuthResult::replayed);
  const std::vector<std::uint8_t> newer = signed_arm(k, 0, 7, kT0 + 1, s1);
  EXPECT_EQ(after.verify(newer.data(), newer.size(), 0), AuthResult::ok);
}

TEST(SignedCommand, AnotherBootsSessionIsRefusedWhateverItsStamp) {
  const Keyed k(1);
  CommandAuthenticator first;
  boot(first, k, 0, 0, 7);
  const std::vector<std::uint8_t> p = signed_arm(k, 0, 0, kT0, first.session());
  ASSERT_EQ(first.verify(p.data(), p.size(), 0), AuthResult::ok);
  // The next boot, with no stamp kept at all: the recorded command is another session's.
  CommandAuthenticator next;
  boot(next, k, 0, 0, 8);
  EXPECT_NE(next.session(), first.session());
  EXPECT_EQ(next.verify(p.data(), p.size(), 0), AuthResult::other_session);
  // So is the same key with another salt (provisioned again, or a second platform).
  CommandAuthenticator resalted;
  boot(resalted, k, 0, 0, 7, kSalt + 1);
  EXPECT_EQ(resalted.verify(p.data(), p.size(), 0), AuthResult::other_session);
  // Signed for this boot, the same command is taken.
  const std::vector<std::uint8_t> q = signed_arm(k, 0, 0, kT0, next.session());
  EXPECT_EQ(next.verify(q.data(), q.size(), 0), AuthResult::ok);
  // A session is a keyed function of the salt and the boot: another key, another value.
  const Keyed other(2);
  EXPECT_NE(derive_session(other.mac, kSalt, 7), derive_session(k.mac, kSalt, 7));
  EXPECT_EQ(derive_session(k.mac, kSalt, 7), first.session());
}

TEST(SignedCommand, NothingIsTakenUntilTheSessionIsStored) {
  const Keyed k(1);
  CommandAuthenticator a;
  a.set_key(0, k.key, 0);
  EXPECT_EQ(a.session(), 0U);
  a.start_session(kSalt, 1);
  EXPECT_FALSE(a.session_is_stored());
  const std::vector<std::uint8_t> p = signed_arm(k, 0, 0, kT0, a.session());
  EXPECT_EQ(a.verify(p.data(), p.size(), 0), AuthResult::session_unsaved);
  EXPECT_EQ(a.high_water(), 0U);  // nothing recorded: the same command is taken later
  a.session_stored();
  EXPECT_EQ(a.verify(p.data(), p.size(), 0), AuthResult::ok);
  // A new key closes the session until one is started and stored again.
  a.set_key(0, k.key, a.high_water());
  const std::vector<std::uint8_t> q = signed_arm(k, 0, 0, kT0 + 1, derive_session(k.mac, kSalt, 1));
  EXPECT_EQ(a.verify(q.data(), q.size(), 0), AuthResult::other_session);
}

TEST(SignedCommand, ReasonsHaveNames) {
  for (int r = 0; r <= static_cast<int>(AuthResult::session_unsaved); ++r) {
    EXPECT_STRNE(to_string(static_cast<AuthResult>(r)), "unknown") << r;
  }
}

}  // namespace
}  // namespace stewart::protocol
