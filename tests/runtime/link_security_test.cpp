// Who may command the platform (protocol/signed_command.hpp through the Firmware): an
// unsigned, forged, replayed or stale command is refused with its own reason, counted, and
// changes nothing; a platform without a key refuses everything unless started insecure;
// the key and the newest stamp survive a reboot through the parameter image.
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
  const protocol::Reply r = b.unsigned_command(FwBench::cmd(MsgType::arm));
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
  const std::vector<std::uint8_t> p = signed_payload(forger, FwBench::cmd(MsgType::arm), 900, test::kBenchStampBase + 1e9);
  EXPECT_EQ(b.send_payload(p.data(), p.size(), 900).reason, NackReason::bad_signature);
  station::CommandSigner wrong_id(test::kBenchKey, test::kBenchKeyId + 1, 0);
  const std::vector<std::uint8_t> q = signed_payload(wrong_id, FwBench::cmd(MsgType::arm), 901, test::kBenchStampBase + 1e9);
  EXPECT_EQ(b.send_payload(q.data(), q.size(), 901).reason, NackReason::unknown_key);
  // A genuine command with any one byte changed: refused, whatever the byte.
  station::CommandSigner genuine(test::kBenchKey, test::kBenchKeyId, 5);
  protocol::Command go = b.goto_cmd(model::home_pose(b.profile.geometry), 2000);
  const std::vector<std::uint8_t> g = signed_payload(genuine, go, 902, test::kBenchStampBase + 2e9);
  for (std::size_t i = 0; i < g.size(); ++i) {
    std::vector<std::uint8_t> bad = g;
    bad[i] ^= 0x40;
    const protocol::Reply r = b.send_payload(bad.data(), bad.size(), static_cast<std::uint16_t>(i == 2 || i == 3 ? (bad[2] | (bad[3] << 8)) : 902));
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
  const std::vector<std::uint8_t> arm = signed_payload(host, FwBench::cmd(MsgType::arm), 500, test::kBenchStampBase + b.ms * 100);
  ASSERT_EQ(b.send_payload(arm.data(), arm.size(), 500).type, MsgType::ack);
  b.run_ms(100);
  ASSERT_EQ(b.command(FwBench::cmd(MsgType::disarm)).type, MsgType::ack);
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
  const std::uint64_t now = test::kBenchStampBase + b.ms * protocol::kStampPerMs;
  const std::vector<std::uint8_t> p =
      signed_payload(late, FwBench::cmd(MsgType::arm), 600, now - 61000 * protocol::kStampPerMs);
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
  std::vector<std::uint8_t> p = signed_payload(host, FwBench::cmd(MsgType::param_list), 1, 1000);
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
  protocol::Command c = FwBench::cmd(MsgType::param_get);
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
  const std::vector<std::uint8_t> get =
      signed_payload(host, FwBench::cmd(MsgType::param_save), 700, test::kBenchStampBase + b.ms * 100);
  b.send_payload(get.data(), get.size(), 700);  // answered once written
  std::size_t n = 0;
  const std::uint8_t* image = b.fw.save_request(n);
  ASSERT_NE(image, nullptr);
  const std::vector<std::uint8_t> saved(image, image + n);
  b.fw.save_done(true);

  // The next boot, from that image: the key is there (nothing re-provisioned), and the
  // command captured before the save is a replay for any sender.
  const Clock clock{[](void*) -> std::uint32_t { return 0; }, nullptr, 1};
  Firmware fw(params::kDefault, clock);
  ASSERT_EQ(fw.load_params(saved.data(), saved.size()), ImageLoad::ok);
  EXPECT_TRUE(fw.has_key());
  std::uint8_t frame[protocol::kLinkMaxFrame];
  fw.on_link_bytes(frame, protocol::encode_link_frame(get.data(), get.size(), frame, sizeof frame));
  EXPECT_EQ(fw.counter(kReplayedCommands), 1U);
  EXPECT_EQ(fw.accepted_commands(), 0U);
  station::CommandSigner later(test::kBenchKey, test::kBenchKeyId, 4);
  const std::vector<std::uint8_t> fresh =
      signed_payload(later, FwBench::cmd(MsgType::param_save), 701, host.last_stamp() + 1);
  fw.on_link_bytes(frame, protocol::encode_link_frame(fresh.data(), fresh.size(), frame, sizeof frame));
  EXPECT_EQ(fw.accepted_commands(), 1U);
}

}  // namespace
}  // namespace stewart::runtime
