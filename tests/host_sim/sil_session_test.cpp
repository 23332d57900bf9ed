// The stepped simulation (sil/sil_session.hpp): it boots to IDLE, takes commands over the
// link as an operator sends them, moves the platform as run_sil does, refuses what the
// firmware refuses, and a seed gives the same run every time.
#include <gtest/gtest.h>

#include <cmath>

#include "protocol/link_messages.hpp"
#include "sil/sil_session.hpp"

namespace stewart::sim {
namespace {

using protocol::MsgType;

constexpr std::uint64_t kBootLimitTicks = 10000;

SilConfig config(std::uint64_t seed) {
  SilConfig c;
  c.seed = seed;
  return c;
}

// Boots, arms, and returns with the arm's reply.
void boot_and_arm(SilSession& s) {
  ASSERT_TRUE(s.advance_until(runtime::Mode::idle, kBootLimitTicks)) << s.error();
  const std::uint16_t seq = s.send(protocol::make_command(MsgType::arm));
  ASSERT_TRUE(s.advance(2));
  const protocol::Reply* r = s.reply_to(seq);
  ASSERT_NE(r, nullptr);
  ASSERT_EQ(r->type, MsgType::ack) << protocol::to_string(r->reason);
  ASSERT_EQ(s.firmware().mode(), runtime::Mode::run);
}

TEST(SilSession, BootsArmsAndHolds) {
  SilSession s(config(1));
  boot_and_arm(s);
  const model::Vec6 q0 = s.truth().q;
  ASSERT_TRUE(s.advance(2000));
  EXPECT_LT((s.truth().q - q0).head<3>().cwiseAbs().maxCoeff(), 0.001);
  EXPECT_EQ(s.firmware().faults(), 0U);
  EXPECT_GT(s.telemetry().time_ms, 0U) << "telemetry comes over the link";
}

TEST(SilSession, AGotoArrivesAndAPoseOutOfReachIsRefusedWithNothingChanged) {
  SilSession s(config(2));
  boot_and_arm(s);
  protocol::Command g = protocol::make_command(MsgType::goto_pose);
  const model::Vec6 q0 = s.truth().q;
  for (int i = 0; i < 6; ++i) g.pose[i] = static_cast<float>(q0(i));
  g.pose[2] += 0.01f;
  g.duration_ms = 1000;
  const std::uint16_t seq = s.send(g);
  ASSERT_TRUE(s.advance(4000));
  ASSERT_NE(s.reply_to(seq), nullptr);
  EXPECT_EQ(s.reply_to(seq)->type, MsgType::ack);
  EXPECT_NEAR(s.truth().q(2), q0(2) + 0.01, 0.002);
  const model::Vec6 there = s.truth().q;
  g.pose[2] += 1.0f;  // a metre up: no leg reaches
  const std::uint16_t far = s.send(g);
  ASSERT_TRUE(s.advance(1000));
  ASSERT_NE(s.reply_to(far), nullptr);
  EXPECT_EQ(s.reply_to(far)->type, MsgType::nack);
  EXPECT_EQ(s.firmware().mode(), runtime::Mode::run);
  EXPECT_LT((s.truth().q - there).head<3>().cwiseAbs().maxCoeff(), 0.001);
}

TEST(SilSession, ASeedGivesTheSameRunEveryTime) {
  SilSession a(config(5)), b(config(5)), c(config(6));
  for (SilSession* s : {&a, &b, &c}) {
    ASSERT_TRUE(s->advance_until(runtime::Mode::idle, kBootLimitTicks));
    s->send(protocol::make_command(MsgType::arm));
    ASSERT_TRUE(s->advance(3000));
  }
  EXPECT_EQ(a.ticks(), b.ticks());
  EXPECT_EQ(a.truth().q, b.truth().q) << "bit for bit";
  EXPECT_EQ(a.firmware().estimate(), b.firmware().estimate());
  EXPECT_NE(a.firmware().estimate(), c.firmware().estimate()) << "another seed, other sensor noise";
}

}  // namespace
}  // namespace stewart::sim
