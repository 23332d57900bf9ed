// Who may command the platform (protocol/signed_command.hpp through the Firmware): an
// unsigned, forged, replayed or stale command is refused with its own reason, counted, and
// changes nothing; a platform without a key refuses everything unless started insecure;
// the key and the newest stamp survive a reboot through the parameter image, and nothing
// signed in one boot (or one provisioning) is obeyed in another.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "support/fw_bench.hpp"

namespace stewart::runtime {
namespace {

using protocol::MsgType;
using protocol::NackReason;
using test::FwBench;

// A signed payload as a host would send it, kept to be sent again.
std::vector<std::uint8_t> signed_payload(station::CommandSigner& s, protocol::Command c, std::uint16_t seq,
                                         std::uint64_t stamp) {
  c.seq = seq;
  std::vector<std::uint8_t> p(protocol::kLinkMaxPayload);
  p.resize(s.encode(c, stamp, p.data(), p.size()));
  return p;
}

TEST(LinkSecurity, AnUnsignedCommandIsRefusedAndCounted) {
  FwBench b;
  ASSERT_TRUE(b.boot_to_idle());
  const protocol::Reply r = b.unsigned_command(protocol::make_command(MsgType::arm));
  EXPECT_EQ(r.type, MsgType::nack);
  EXPECT_EQ(r.reason, NackReason::unsigned_command);
  b.run_ms(50);
  EXPECT_EQ(b.fw.mode(), Mode::idle);
  EXPECT_EQ(b.fw.counter(kUnsignedCommands), 1U);
  EXPECT_EQ(b.telemetry.back().counters[kUnsignedCommands], 1U);
  EXPECT_EQ(b.telemetry.back().link_flags & protocol::kLinkFlagKey, protocol::kLinkFlagKey);
  EXPECT_EQ(b.telemetry.back().link_flags & protocol::kLinkFlagInsecure, 0U);
}

TEST(LinkSecurity, AForgedCommandIsRefused) {
  FwBench b;
  ASSERT_TRUE(b.boot_to_idle());
  std::uint8_t other[protocol::kKeySize] = {};
  other[0] = 1;
  station::CommandSigner forger(other, test::kBenchKeyId, 0);
  const std::vector<std::uint8_t> p =
      signed_payload(forger, protocol::make_command(MsgType::arm), 900, test::kBenchStampBase + 1e9);
  EXPECT_EQ(b.send_payload(p.data(), p.size(), 900).reason, NackReason::bad_signature);
  station::CommandSigner wrong_id(test::kBenchKey, test::kBenchKeyId + 1, 0);
  const std::vector<std::uint8_t> q =
      signed_payload(wrong_id, protocol::make_command(MsgType::arm), 901, test::kBenchStampBase + 1e9);
  EXPECT_EQ(b.send_payload(q.data(), q.size(), 901).reason, NackReason::unknown_key);
  // A genuine command with any one byte changed: refused, whatever the byte.
  station::CommandSigner genuine(test::kBenchKey, test::kBenchKeyId, 5);
  genuine.set_session(b.fw.session());
  protocol::Command go = b.goto_cmd(model::home_pose(b.profile.geometry), 2000);
  const std::vector<std::uint8_t> g = signed_payload(genuine, go, 902, test::kBenchStampBase + 2e9);
  for (std::size_t i = 0; i < g.size(); ++i) {
    std::vector<std::uint8_t> bad = g;
    bad[i] ^= 0x40;
    const protocol::Reply r = b.send_payload(
        bad.data(), bad.size(), static_cast<std::uint16_t>(i == 2 || i == 3 ? (bad[2] | (bad[3] << 8)) : 902));
    EXPECT_EQ(r.type, MsgType::nack) << i;
  }
  b.run_ms(50);
  EXPECT_EQ(b.fw.mode(), Mode::idle);
  EXPECT_EQ(b.fw.faults(), 0U);
  // Every byte but the type and the version (those are refused as unreadable first).
  EXPECT_EQ(b.fw.counter(kBadSignatures), 2U + g.size() - 2U);
}

TEST(LinkSecurity, AReplayedCommandIsRefused) {
  FwBench b;
  ASSERT_TRUE(b.boot_to_idle());
  station::CommandSigner host(test::kBenchKey, test::kBenchKeyId, 2);
  host.set_session(b.fw.session());
  const std::vector<std::uint8_t> arm =
      signed_payload(host, protocol::make_command(MsgType::arm), 500, test::kBenchStampBase + b.ms * 100);
  ASSERT_EQ(b.send_payload(arm.data(), arm.size(), 500).type, MsgType::ack);
  b.run_ms(100);
  ASSERT_EQ(b.command(protocol::make_command(MsgType::disarm)).type, MsgType::ack);
  b.run_ms(50);
  // The captured arm, sent again by someone who saw it on the wire.
  EXPECT_EQ(b.send_payload(arm.data(), arm.size(), 500).reason, NackReason::replayed);
  b.run_ms(50);
  EXPECT_EQ(b.fw.mode(), Mode::idle);
  EXPECT_EQ(b.fw.counter(kReplayedCommands), 1U);
}

TEST(LinkSecurity, AStaleCommandIsRefused) {
  FwBench b;
  ASSERT_TRUE(b.boot_to_idle());
  // A sender never seen before, stamped more than a minute behind the platform's clock.
  station::CommandSigner late(test::kBenchKey, test::kBenchKeyId, 9);
  late.set_session(b.fw.session());
  const std::uint64_t now = test::kBenchStampBase + b.ms * protocol::kStampPerMs;
  const std::vector<std::uint8_t> p =
      signed_payload(late, protocol::make_command(MsgType::arm), 600, now - 61000 * protocol::kStampPerMs);
  EXPECT_EQ(b.send_payload(p.data(), p.size(), 600).reason, NackReason::stale);
  EXPECT_EQ(b.fw.counter(kStaleCommands), 1U);
  b.run_ms(20);
  EXPECT_EQ(b.fw.mode(), Mode::idle);
}

TEST(LinkSecurity, WithoutAKeyEverythingIsRefusedUnlessInsecure) {
  const Clock clock{[](void*) -> std::uint32_t { return 0; }, nullptr, 1};
  Firmware fw(params::kDefault, clock);
  fw.load_params(nullptr, 0);
  station::CommandSigner host(test::kBenchKey, test::kBenchKeyId, 0);
  std::vector<std::uint8_t> p = signed_payload(host, protocol::make_command(MsgType::param_list), 1, 1000);
  protocol::LinkDecoder d;
  std::vector<protocol::Reply> replies;
  const auto send = [&](const std::vector<std::uint8_t>& payload) {
    std::uint8_t frame[protocol::kLinkMaxFrame];
    fw.on_link_bytes(frame, protocol::encode_link_frame(payload.data(), payload.size(), frame, sizeof frame));
    std::uint8_t out[2048];
    d.feed(out, fw.take_link_bytes(out, sizeof out), [&](const std::uint8_t* q, std::size_t n) {
      protocol::Reply r{};
      if (protocol::decode_reply(q, n, r) == protocol::LinkDecode::ok) replies.push_back(r);
    });
  };
  send(p);
  ASSERT_EQ(replies.size(), 1U);
  EXPECT_EQ(replies[0].reason, NackReason::no_key);
  std::vector<std::uint8_t> u(64);
  protocol::Command c = protocol::make_command(MsgType::param_get);
  c.param_id = 999;
  u.resize(protocol::encode_command(c, u.data(), u.size()));
  send(u);
  EXPECT_EQ(replies.back().reason, NackReason::unsigned_command);
  fw.set_insecure(true);
  send(u);
  EXPECT_EQ(replies.back().reason, NackReason::unknown_param);  // judged on its merits now
  EXPECT_EQ(fw.accepted_commands(), 1U);
}

TEST(LinkSecurity, TheKeyAndTheNewestStampSurviveAReboot) {
  FwBench b;
  ASSERT_TRUE(b.boot_to_idle());
  station::CommandSigner host(test::kBenchKey, test::kBenchKeyId, 4);
  host.set_session(b.fw.session());
  const std::vector<std::uint8_t> get =
      signed_payload(host, protocol::make_command(MsgType::param_save), 700, test::kBenchStampBase + b.ms * 100);
  b.send_payload(get.data(), get.size(), 700);  // answered once written
  std::size_t n = 0;
  const std::uint8_t* image = b.fw.save_request(n);
  ASSERT_NE(image, nullptr);
  const std::vector<std::uint8_t> saved(image, image + n);
  b.fw.save_done(true);

  // The next boot, from that image: the key is there (nothing re-provisioned), its boot
  // save stored, and the command captured before the save is refused.
  const Clock clock{[](void*) -> std::uint32_t { return 0; }, nullptr, 1};
  Firmware fw(params::kDefault, clock);
  ASSERT_EQ(fw.load_params(saved.data(), saved.size()), ImageLoad::ok);
  EXPECT_TRUE(fw.has_key());
  ASSERT_NE(fw.save_request(n), nullptr);
  fw.save_done(true);
  std::uint8_t frame[protocol::kLinkMaxFrame];
  fw.on_link_bytes(frame, protocol::encode_link_frame(get.data(), get.size(), frame, sizeof frame));
  EXPECT_EQ(fw.counter(kReplayedCommands), 1U);
  EXPECT_EQ(fw.accepted_commands(), 0U);
  // Signed for this boot, but stamped at or below the stored stamp: still a replay.
  station::CommandSigner later(test::kBenchKey, test::kBenchKeyId, 4);
  later.set_session(fw.session());
  const std::vector<std::uint8_t> old_stamp =
      signed_payload(later, protocol::make_command(MsgType::param_save), 702, host.last_stamp());
  fw.on_link_bytes(frame, protocol::encode_link_frame(old_stamp.data(), old_stamp.size(), frame, sizeof frame));
  EXPECT_EQ(fw.counter(kReplayedCommands), 2U);
  EXPECT_EQ(fw.accepted_commands(), 0U);
  const std::vector<std::uint8_t> fresh =
      signed_payload(later, protocol::make_command(MsgType::param_save), 701, host.last_stamp() + 1);
  fw.on_link_bytes(frame, protocol::encode_link_frame(fresh.data(), fresh.size(), frame, sizeof frame));
  EXPECT_EQ(fw.accepted_commands(), 1U);
}

// provision_key on the link: only a shell whose link is a local line (the Zynq's serial
// cable) takes it, only while there is no key, and answers once the store holds it.
struct Bare {
  Bare() : fw(params::kDefault, Clock{[](void*) -> std::uint32_t { return 0; }, nullptr, 1}) {
    fw.load_params(nullptr, 0);
  }
  protocol::Reply send(protocol::Command c, bool sign = false) {
    c.seq = ++seq;
    std::uint8_t payload[protocol::kLinkMaxPayload];
    const std::size_t n = sign ? signer.encode(c, 7000 + seq, payload, sizeof payload)
                               : protocol::encode_command(c, payload, sizeof payload);
    std::uint8_t frame[protocol::kLinkMaxFrame];
    fw.on_link_bytes(frame, protocol::encode_link_frame(payload, n, frame, sizeof frame));
    return drain(c.seq);
  }
  protocol::Reply drain(std::uint16_t want) {
    std::uint8_t out[2048];
    protocol::Reply got{protocol::MsgType::telemetry, 0, protocol::MsgType::telemetry, 0, NackReason::none, 0};
    d.feed(out, fw.take_link_bytes(out, sizeof out), [&](const std::uint8_t* q, std::size_t n) {
      protocol::Reply r{};
      if (protocol::decode_reply(q, n, r) == protocol::LinkDecode::ok && r.command_seq == want) got = r;
      if (protocol::decode_reply(q, n, r) == protocol::LinkDecode::ok) signer.set_session(r.session);
    });
    return got;
  }
  static protocol::Command provision(std::uint8_t id, const std::uint8_t (&key)[protocol::kKeySize],
                                     std::uint64_t salt = 77) {
    protocol::Command c = protocol::make_command(MsgType::provision_key);
    c.key_id = id;
    std::memcpy(c.key, key, sizeof key);
    c.salt = salt;
    return c;
  }
  Firmware fw;
  station::CommandSigner signer{test::kBenchKey, test::kBenchKeyId, 0};
  protocol::LinkDecoder d;
  std::uint16_t seq = 0;
};

TEST(LinkSecurity, AKeyIsProvisionedOverALocalLineOnlyAndOnlyOnce) {
  Bare b;
  // A network shell (the myRIO's UDP, the twin): refused, nothing stored.
  protocol::Reply r = b.send(Bare::provision(test::kBenchKeyId, test::kBenchKey));
  EXPECT_EQ(r.reason, NackReason::not_local);
  EXPECT_FALSE(b.fw.has_key());
  std::size_t n = 0;
  EXPECT_EQ(b.fw.save_request(n), nullptr);

  // The Zynq's serial link: taken, and answered only once the shell has stored it.
  b.fw.set_local_provisioning(true);
  r = b.send(Bare::provision(test::kBenchKeyId, test::kBenchKey));
  EXPECT_EQ(r.type, MsgType::telemetry) << "no answer before the save";
  EXPECT_TRUE(b.fw.has_key());
  const std::uint8_t* image = b.fw.save_request(n);
  ASSERT_NE(image, nullptr);
  const std::vector<std::uint8_t> saved(image, image + n);
  b.fw.save_done(true);
  r = b.drain(b.seq);
  EXPECT_EQ(r.type, MsgType::ack);
  EXPECT_EQ(r.command, MsgType::provision_key);
  // Commands are now judged by that key, for the session the ack carried; a second
  // provisioning is refused, signed or not.
  EXPECT_EQ(r.session, b.fw.session());
  EXPECT_EQ(b.send(protocol::make_command(MsgType::param_list)).reason, NackReason::unsigned_command);
  EXPECT_EQ(b.send(protocol::make_command(MsgType::heartbeat), true).type, MsgType::ack);
  const std::uint8_t other[protocol::kKeySize] = {9, 9, 9};
  EXPECT_EQ(b.send(Bare::provision(1, other)).reason, NackReason::key_present);
  EXPECT_EQ(b.send(Bare::provision(1, other), true).reason, NackReason::key_present);
  EXPECT_EQ(b.send(protocol::make_command(MsgType::heartbeat), true).type, MsgType::ack) << "the first key stands";
  // It is in the image the shell stored: the next boot has it.
  Firmware next(params::kDefault, Clock{[](void*) -> std::uint32_t { return 0; }, nullptr, 1});
  ASSERT_EQ(next.load_params(saved.data(), saved.size()), ImageLoad::ok);
  EXPECT_TRUE(next.has_key());
}

TEST(LinkSecurity, AProvisioningTheShellCannotStoreIsSaid) {
  Bare b;
  b.fw.set_local_provisioning(true);
  b.send(Bare::provision(test::kBenchKeyId, test::kBenchKey));
  b.fw.save_done(false);
  const protocol::Reply r = b.drain(b.seq);
  EXPECT_EQ(r.type, MsgType::nack);
  EXPECT_EQ(r.reason, NackReason::storage_failed);
  EXPECT_TRUE(b.fw.has_key());
  // Its session is not stored, so nothing is taken yet; the refusal asks for the save again,
  // and once that is written the key is in use.
  b.signer.set_session(b.fw.session());
  EXPECT_EQ(b.send(protocol::make_command(MsgType::heartbeat), true).reason, NackReason::session_unsaved);
  std::size_t n = 0;
  ASSERT_NE(b.fw.save_request(n), nullptr) << "tried again";
  b.fw.save_done(true);
  EXPECT_EQ(b.send(protocol::make_command(MsgType::heartbeat), true).type, MsgType::ack);
}

TEST(LinkSecurity, StorageWithNothingUsableBootsOnTheDefaultsAndSaysWhy) {
  Bare b;
  b.fw.no_params(ImageLoad::corrupt);
  EXPECT_FALSE(b.fw.has_key());
  EXPECT_EQ(b.fw.counter(kParamLoadFailures), 2U);  // the constructor's load_params, and this
  b.fw.no_params(ImageLoad::ok);                    // not a reason: reported as missing
  EXPECT_EQ(b.fw.counter(kParamLoadFailures), 3U);
}

}  // namespace
}  // namespace stewart::runtime
