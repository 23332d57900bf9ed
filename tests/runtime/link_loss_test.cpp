// The link-loss failsafe (runtime/link_watchdog.hpp through the Firmware): heartbeats that
// stop, drop out, arrive late or arrive replayed, and what the platform does then: a hold
// that ramps to rest, then the disarm with its own fault bit and time, no drop of the drives
// while it ramps.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "runtime/link_watchdog.hpp"
#include "support/fw_bench.hpp"

namespace stewart::runtime {
namespace {

using protocol::MsgType;
using protocol::NackReason;
using test::FwBench;

constexpr int kTimeout = params::kLinkLossTimeoutMs;
constexpr int kStop = static_cast<int>(LinkWatchdog::kStopRampMs + LinkWatchdog::kStopSettleMs);

// Booted, armed and running a goto that keeps the platform moving for a while.
void run_moving(FwBench& b) {
  ASSERT_TRUE(b.boot_to_idle());
  ASSERT_EQ(b.command(protocol::make_command(MsgType::arm)).type, MsgType::ack);
  b.run_ms(300);
  model::Vec6 to = model::home_pose(b.profile.geometry);
  to(2) += 0.02;
  ASSERT_EQ(b.command(b.goto_cmd(to, 4000)).type, MsgType::ack);
  b.run_ms(1000);
  ASSERT_EQ(b.fw.mode(), Mode::run);
}

TEST(LinkWatchdog, StepsThroughTheStop) {
  LinkWatchdog w;
  EXPECT_EQ(w.step(0, 500), LinkWatchdog::Action::none);  // not watching before arm
  EXPECT_EQ(w.age_ms(10), 0xFFFFFFFFU);
  w.arm(1000);
  EXPECT_EQ(w.step(1500, 500), LinkWatchdog::Action::none);  // exactly the timeout: still fine
  w.heartbeat(1400);
  EXPECT_EQ(w.step(1900, 500), LinkWatchdog::Action::none);
  EXPECT_EQ(w.step(1901, 500), LinkWatchdog::Action::begin_stop);
  EXPECT_TRUE(w.stopping());
  EXPECT_EQ(w.lost_at_ms(), 1901U);
  w.heartbeat(1950);  // too late: the stop runs to its end
  EXPECT_EQ(w.step(1901 + kStop - 1, 500), LinkWatchdog::Action::none);
  EXPECT_EQ(w.step(1901 + kStop, 500), LinkWatchdog::Action::finish_stop);
  EXPECT_FALSE(w.stopping());
  EXPECT_EQ(w.step(5000, 500), LinkWatchdog::Action::none);  // disarmed
}

TEST(LinkLoss, HeartbeatsThatStopBringAHoldARampAndADisarm) {
  FwBench b;
  run_moving(b);
  const std::uint32_t stopped_at = b.ms;
  b.heartbeats = false;
  // Until the timeout nothing changes; the last heartbeat was at most 200 ms before.
  b.run_ms(kTimeout - 200);
  EXPECT_EQ(b.fw.mode(), Mode::run);
  EXPECT_EQ(b.telemetry.back().link_flags & protocol::kLinkFlagStopping, 0U);
  b.run_ms(220);
  EXPECT_EQ(b.telemetry.back().link_flags & protocol::kLinkFlagStopping, protocol::kLinkFlagStopping);
  const std::uint32_t lost = b.telemetry.back().link_loss_ms;
  EXPECT_GT(std::fabs(b.fw.reference().qdot(2)), 1e-3) << "moving when the link went";
  EXPECT_GT(lost, stopped_at);
  EXPECT_LE(lost, stopped_at + kTimeout + 20U);
  // The ramp and the hold: still running with the drives on, the reference coming to rest
  // by the end of the ramp; then the disarm, one stop's length after the loss.
  std::uint32_t end_ms = 0;
  for (int k = 0; k < 2 * kStop / 10 && b.fw.mode() == Mode::run; ++k) {
    ASSERT_TRUE(b.last.drives_enabled) << k;
    if (b.telemetry.back().time_ms > lost + LinkWatchdog::kStopRampMs + 10U) {
      EXPECT_LT(std::fabs(b.fw.reference().qdot(2)), 1e-9) << "at rest after the ramp";
    }
    b.run_ms(10);
    end_ms = b.ms;
  }
  EXPECT_NEAR(static_cast<double>(end_ms), static_cast<double>(lost + kStop), 20.0);
  EXPECT_EQ(b.fw.mode(), Mode::fault);
  EXPECT_EQ(b.fw.faults(), fault_mask(kFaultLinkLoss));
  b.run_ms(1);  // raised in the slow step: the drives are off from the next tick
  EXPECT_FALSE(b.last.drives_enabled);
  // A clear without heartbeats: the condition persists. With them: IDLE, never RUN.
  EXPECT_EQ(b.command(protocol::make_command(MsgType::clear_fault)).reason, NackReason::fault_persists);
  b.heartbeats = true;
  b.run_ms(250);
  EXPECT_EQ(b.command(protocol::make_command(MsgType::clear_fault)).type, MsgType::ack);
  b.run_ms(50);
  EXPECT_EQ(b.fw.mode(), Mode::idle);
  EXPECT_EQ(b.fw_allocs, 0U);
}

TEST(LinkLoss, ADropoutShorterThanTheTimeoutChangesNothing) {
  FwBench b;
  run_moving(b);
  b.heartbeats = false;
  b.run_ms(kTimeout - 250);  // with the 200 ms spacing, the gap stays below the timeout
  b.heartbeats = true;
  b.run_ms(2000);
  EXPECT_EQ(b.fw.mode(), Mode::run);
  EXPECT_EQ(b.telemetry.back().link_loss_ms, 0U);
  EXPECT_LT(b.telemetry.back().heartbeat_age_ms, 201U);
}

TEST(LinkLoss, LateHeartbeatsAreALostLink) {
  FwBench b;
  run_moving(b);
  b.heartbeats = false;
  // Every 600 ms: each arrives, but after the 500 ms timeout.
  for (int k = 0; k < 4 && b.fw.mode() == Mode::run; ++k) {
    b.run_ms(600);
    b.command(protocol::make_command(MsgType::heartbeat));
  }
  b.run_ms(kStop + 100);
  EXPECT_EQ(b.fw.faults(), fault_mask(kFaultLinkLoss));
}

TEST(LinkLoss, ReplayedHeartbeatsDoNotKeepItRunning) {
  FwBench b;
  run_moving(b);
  b.heartbeats = false;
  protocol::Command hb = protocol::make_command(MsgType::heartbeat);
  hb.seq = 4000;
  std::vector<std::uint8_t> p(protocol::kLinkMaxPayload);
  p.resize(b.signer.encode(hb, test::kBenchStampBase + b.ms * 100, p.data(), p.size()));
  ASSERT_EQ(b.send_payload(p.data(), p.size(), 4000).type, MsgType::ack);
  // An attacker keeps the platform "connected" by replaying the captured heartbeat.
  for (int k = 0; k < 20; ++k) {
    b.run_ms(100);
    b.send_payload(p.data(), p.size(), 4000);
  }
  EXPECT_EQ(b.fw.faults(), fault_mask(kFaultLinkLoss));
  EXPECT_GE(b.fw.counter(kReplayedCommands), 15U);
}

TEST(LinkLoss, DuringTheStopOnlyDisarmIsTaken) {
  FwBench b;
  run_moving(b);
  b.heartbeats = false;
  b.run_ms(kTimeout + 20);
  ASSERT_NE(b.telemetry.back().link_flags & protocol::kLinkFlagStopping, 0U);
  EXPECT_EQ(b.command(b.goto_cmd(model::home_pose(b.profile.geometry), 2000)).reason, NackReason::link_lost);
  EXPECT_EQ(b.command(protocol::make_command(MsgType::hold)).reason, NackReason::link_lost);
  protocol::Command run = protocol::make_command(MsgType::run_scenario);
  run.scenario = 1;
  EXPECT_EQ(b.command(run).reason, NackReason::link_lost);
  EXPECT_EQ(b.command(protocol::make_command(MsgType::disarm)).type, MsgType::ack);
  b.run_ms(50);
  EXPECT_EQ(b.fw.mode(), Mode::idle);
  EXPECT_EQ(b.fw.faults(), 0U);  // the operator stopped it first: no fault
}

TEST(LinkLoss, TheTimeoutIsAParameter) {
  FwBench b;
  ASSERT_TRUE(b.boot_to_idle());
  ASSERT_EQ(b.param_set(70, 1500.0).type, MsgType::ack);
  ASSERT_EQ(b.command(protocol::make_command(MsgType::arm)).type, MsgType::ack);
  b.heartbeats = false;
  b.run_ms(1400);
  EXPECT_EQ(b.telemetry.back().link_flags & protocol::kLinkFlagStopping, 0U);
  b.run_ms(200);
  EXPECT_NE(b.telemetry.back().link_flags & protocol::kLinkFlagStopping, 0U);
}

TEST(LinkLoss, IdleNeedsNoHeartbeat) {
  FwBench b;
  ASSERT_TRUE(b.boot_to_idle());
  b.heartbeats = false;
  b.run_ms(3000);
  EXPECT_EQ(b.fw.mode(), Mode::idle);
  EXPECT_EQ(b.fw.faults(), 0U);
}

}  // namespace
}  // namespace stewart::runtime
