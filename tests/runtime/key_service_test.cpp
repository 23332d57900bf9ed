// The key and its boot session (runtime/key_service.hpp), on their own: what a provisioning,
// a loaded image and a write do to the session, and the answer kept for a refused sender.
// The same rules through the whole firmware are boot_session_test and link_security_test.
#include <gtest/gtest.h>

#include <cstdint>

#include "protocol/link_frame.hpp"
#include "protocol/link_messages.hpp"
#include "protocol/signed_command.hpp"
#include "runtime/key_service.hpp"

namespace stewart::runtime {
namespace {

using protocol::AuthResult;
using protocol::NackReason;

constexpr std::uint8_t kKeyId = 3;
constexpr std::uint64_t kSalt = 0x1122334455667788ULL;

struct Key {
  std::uint8_t bytes[protocol::kKeySize];
  protocol::HmacSha256 mac;
  Key() {
    for (std::size_t i = 0; i < protocol::kKeySize; ++i) bytes[i] = static_cast<std::uint8_t>(7 * i + 1);
    mac.set_key(bytes, sizeof bytes);
  }
};

// An arm command signed for `session` by sender 1 at `stamp`; its length.
std::size_t signed_arm(const Key& k, std::uint32_t session, std::uint64_t stamp, std::uint8_t (&buf)[128]) {
  const std::size_t n = protocol::encode_command(protocol::make_command(protocol::MsgType::arm), buf, sizeof buf);
  return protocol::sign_payload(buf, n, sizeof buf, k.mac, kKeyId, 1, session, stamp);
}

TEST(KeyService, WithoutAKeyNothingVerifiesAndNoSessionIsOpen) {
  KeyService keys;
  const Key k;
  std::uint8_t buf[128];
  const std::size_t n = signed_arm(k, 0, 1000, buf);
  ASSERT_GT(n, 0U);
  EXPECT_FALSE(keys.has_key());
  EXPECT_EQ(keys.session(), 0U);
  EXPECT_EQ(keys.verify(buf, n, 0), AuthResult::no_key);
  // A write without a key opens nothing.
  keys.saved();
  EXPECT_FALSE(keys.session_stored());
  EXPECT_FALSE(keys.resume_loaded());
}

TEST(KeyService, AProvisionedKeySignsOnlyOnceItsSessionIsStored) {
  KeyService keys;
  const Key k;
  keys.provision(kKeyId, k.bytes, kSalt);
  EXPECT_TRUE(keys.has_key());
  EXPECT_EQ(keys.boots(), 1U);
  EXPECT_TRUE(keys.session_fresh());
  EXPECT_EQ(keys.session(), protocol::derive_session(k.mac, kSalt, 1));
  EXPECT_FALSE(keys.session_stored());
  std::uint8_t buf[128];
  std::size_t n = signed_arm(k, keys.session(), 1000, buf);
  EXPECT_EQ(keys.verify(buf, n, 0), AuthResult::session_unsaved);
  keys.saved();
  EXPECT_TRUE(keys.session_stored());
  n = signed_arm(k, keys.session(), 1001, buf);
  EXPECT_EQ(keys.verify(buf, n, 0), AuthResult::ok);
  // The image to write holds the newest stamp accepted.
  EXPECT_EQ(keys.record_to_save().stamp_high_water, 1001U);
  // The same command again is a replay; one for another session is refused as such.
  EXPECT_EQ(keys.verify(buf, n, 0), AuthResult::replayed);
  n = signed_arm(k, keys.session() + 1U, 1002, buf);
  EXPECT_EQ(keys.verify(buf, n, 0), AuthResult::other_session);
}

TEST(KeyService, ALoadedKeyOpensTheNextBootsSessionWithItsStamps) {
  const Key k;
  KeyRecord stored;
  {
    KeyService first;
    first.provision(kKeyId, k.bytes, kSalt);
    first.saved();
    std::uint8_t buf[128];
    const std::size_t n = signed_arm(k, first.session(), 5000, buf);
    ASSERT_EQ(first.verify(buf, n, 0), AuthResult::ok);
    stored = first.record_to_save();
  }
  KeyService keys;
  keys.record_to_load() = stored;
  EXPECT_TRUE(keys.resume_loaded());  // the raised count must be stored
  EXPECT_EQ(keys.boots(), 2U);
  EXPECT_EQ(keys.session(), protocol::derive_session(k.mac, kSalt, 2));
  EXPECT_FALSE(keys.session_stored());
  keys.saved();
  std::uint8_t buf[128];
  // Stamps at or below the stored high-water mark were seen in an earlier boot.
  std::size_t n = signed_arm(k, keys.session(), 5000, buf);
  EXPECT_EQ(keys.verify(buf, n, 0), AuthResult::replayed);
  n = signed_arm(k, keys.session(), 5001, buf);
  EXPECT_EQ(keys.verify(buf, n, 0), AuthResult::ok);
  keys.forget();
  EXPECT_FALSE(keys.has_key());
  EXPECT_EQ(keys.record_to_save().present, false);
}

TEST(KeyService, AtTheLastBootCountNoSessionIsNewAndNoneOpens) {
  const Key k;
  KeyService keys;
  keys.provision(kKeyId, k.bytes, kSalt);
  KeyRecord stored = keys.record_to_save();
  stored.boots = KeyRecord::kBootsMax;
  KeyService last;
  last.record_to_load() = stored;
  EXPECT_FALSE(last.resume_loaded());
  EXPECT_FALSE(last.session_fresh());
  EXPECT_EQ(last.boots(), KeyRecord::kBootsMax);
  last.saved();
  EXPECT_FALSE(last.session_stored());
  std::uint8_t buf[128];
  const std::size_t n = signed_arm(k, last.session(), 1000, buf);
  EXPECT_EQ(last.verify(buf, n, 0), AuthResult::session_unsaved);
}

TEST(KeyService, OnlyTheSendersOwnRefusalsAreKeptAndOnlyWhenAsked) {
  KeyService keys;
  const std::uint8_t reply[] = {9, 8, 7, 6, 5, 4, 3, 2, 1, 0, 1, 2};
  // Not asked: nothing is kept.
  EXPECT_FALSE(keys.keep_for_sender(NackReason::other_session, reply, sizeof reply));
  keys.set_sender_answers(true);
  EXPECT_FALSE(keys.keep_for_sender(NackReason::none, reply, sizeof reply));
  EXPECT_FALSE(keys.keep_for_sender(NackReason::bad_signature, reply, sizeof reply));
  std::uint8_t out[64];
  EXPECT_EQ(keys.take_sender_answer(out, sizeof out), 0U);
  for (NackReason r : {NackReason::other_session, NackReason::session_unsaved}) {
    ASSERT_TRUE(keys.keep_for_sender(r, reply, sizeof reply));
    std::uint8_t framed[64];
    const std::size_t want = protocol::encode_link_frame(reply, sizeof reply, framed, sizeof framed);
    ASSERT_EQ(keys.take_sender_answer(out, sizeof out), want);
    for (std::size_t i = 0; i < want; ++i) EXPECT_EQ(out[i], framed[i]) << i;
    // Taken once.
    EXPECT_EQ(keys.take_sender_answer(out, sizeof out), 0U);
  }
  // A buffer too small gets nothing, and the answer is gone: it was for this datagram.
  ASSERT_TRUE(keys.keep_for_sender(NackReason::session_unsaved, reply, sizeof reply));
  EXPECT_EQ(keys.take_sender_answer(out, 4), 0U);
  EXPECT_EQ(keys.take_sender_answer(out, sizeof out), 0U);
  EXPECT_EQ(keys.take_sender_answer(nullptr, 64), 0U);
}

TEST(KeyService, InsecureIsAFlagOfItsOwn) {
  KeyService keys;
  EXPECT_FALSE(keys.insecure());
  keys.set_insecure(true);
  EXPECT_TRUE(keys.insecure());
  // It changes no verdict: the firmware skips the check when it is set.
  const Key k;
  std::uint8_t buf[128];
  const std::size_t n = signed_arm(k, 0, 1, buf);
  EXPECT_EQ(keys.verify(buf, n, 0), AuthResult::no_key);
}

}  // namespace
}  // namespace stewart::runtime
