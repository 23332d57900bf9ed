// Offboard control (runtime/offboard.hpp through the Firmware): a host's setpoints in joint
// and task space move the platform, each answering a telemetry frame whose round trip the
// telemetry reports; every refusal says why and changes nothing; a setpoint that stops
// coming ends in a soft stop, never a jump; any command of the platform's own takes it back.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "model/geometry.hpp"
#include "model/kinematics.hpp"
#include "runtime/link_watchdog.hpp"
#include "support/fw_bench.hpp"

namespace stewart::runtime {
namespace {

using protocol::MsgType;
using protocol::NackReason;
using test::FwBench;

void armed(FwBench& b) {
  ASSERT_TRUE(b.boot_to_idle());
  ASSERT_EQ(b.command(protocol::make_command(MsgType::arm)).type, MsgType::ack);
  b.run_ms(200);
}

protocol::Command legs_cmd(std::uint32_t frame_ms, const model::Vec6& target, const model::Vec6& rate,
                           double duty_ff = 0.0) {
  protocol::Command c = protocol::make_command(MsgType::offboard_legs);
  c.frame_ms = frame_ms;
  for (int i = 0; i < 6; ++i) {
    c.legs_m[i] = static_cast<float>(target(i));
    c.leg_rate[i] = static_cast<float>(rate(i));
    c.duty_ff[i] = static_cast<float>(duty_ff);
  }
  return c;
}

protocol::Command pose_cmd(std::uint32_t frame_ms, const model::Vec6& q, double force_n = 0.0) {
  protocol::Command c = protocol::make_command(MsgType::offboard_pose);
  c.frame_ms = frame_ms;
  for (int i = 0; i < 6; ++i) {
    c.pose[i] = static_cast<float>(q(i));
    c.force_n[i] = static_cast<float>(force_n);
  }
  return c;
}

model::Vec6 measured_legs(const protocol::Telemetry& t) {
  model::Vec6 v;
  for (int i = 0; i < 6; ++i) v(i) = t.legs_m[i];
  return v;
}

NackReason reason(const protocol::Reply& r) { return r.type == MsgType::ack ? NackReason::none : r.reason; }

TEST(Offboard, JointSpaceSetpointsMoveTheLegsAndTelemetryGivesTheRoundTrip) {
  FwBench b;
  armed(b);
  const model::Vec6 start = measured_legs(b.telemetry.back());
  const model::Vec6 goal = start + model::Vec6::Constant(0.004);  // every leg 4 mm out: z up
  // A host at 100 Hz: each setpoint answers the newest frame, 2 mm/s towards the goal.
  model::Vec6 target = start;
  const double step_m = 0.002 * 0.01;
  std::uint32_t last_frame = 0;
  for (int k = 0; k < 300; ++k) {
    const protocol::Telemetry& t = b.telemetry.back();
    target = (target.array() + step_m).min(goal.array()).matrix();
    const model::Vec6 rate =
        (target - goal).cwiseAbs().maxCoeff() > 0 ? model::Vec6::Constant(0.002) : model::Vec6::Zero();
    ASSERT_EQ(reason(b.command(legs_cmd(t.time_ms, target, rate))), NackReason::none) << k;
    last_frame = t.time_ms;
    b.run_ms(10);
  }
  b.run_ms(500);  // the last setpoint is held until the timeout, then the soft stop
  const protocol::Telemetry& t = b.telemetry.back();
  EXPECT_LT((measured_legs(t) - goal).cwiseAbs().maxCoeff(), 0.0003);
  // The round trip of the last setpoint applied: within a slow period and a tick.
  EXPECT_EQ(t.offboard_frame_ms, last_frame);
  EXPECT_GE(t.offboard_latency_ms, 1U);
  EXPECT_LE(t.offboard_latency_ms, 11U);
}

TEST(Offboard, ATaskSpacePoseIsTrackedAndShownAsTheReference) {
  FwBench b;
  armed(b);
  model::Vec6 q = model::home_pose(b.profile.geometry);
  const model::Vec6 goal = q + (model::Vec6() << 0, 0, 0.003, 0, 0, 0).finished();
  for (int k = 0; k < 250; ++k) {
    const protocol::Telemetry& t = b.telemetry.back();
    q(2) = std::fmin(goal(2), q(2) + 0.00002);
    ASSERT_EQ(reason(b.command(pose_cmd(t.time_ms, q, 5.0))), NackReason::none) << k;
    b.run_ms(10);
    EXPECT_EQ(b.telemetry.back().scenario, static_cast<std::uint8_t>(protocol::ScenarioId::offboard));
  }
  const protocol::Telemetry& t = b.telemetry.back();
  EXPECT_NEAR(t.reference[2], goal(2), 1e-6);
  EXPECT_NEAR(t.force_n[0], 5.0, 1e-6);
  EXPECT_NEAR(b.fw.estimate()(2), goal(2), 0.0005);
}

TEST(Offboard, EveryRefusalSaysWhyAndChangesNothing) {
  FwBench b;
  ASSERT_TRUE(b.boot_to_idle());
  const model::Vec6 legs = measured_legs(b.telemetry.back());
  const model::Vec6 still = model::Vec6::Zero();
  EXPECT_EQ(reason(b.command(legs_cmd(b.telemetry.back().time_ms, legs, still))), NackReason::wrong_mode);
  ASSERT_EQ(b.command(protocol::make_command(MsgType::arm)).type, MsgType::ack);
  b.run_ms(100);
  const std::uint32_t now = b.telemetry.back().time_ms;
  const CommandLimits l = make_command_limits(b.profile);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  model::Vec6 v = legs;
  v(3) = nan;
  EXPECT_EQ(reason(b.command(legs_cmd(now, v, still))), NackReason::not_finite);
  EXPECT_EQ(reason(b.command(legs_cmd(now + 1000, legs, still))), NackReason::late);  // the future
  EXPECT_EQ(reason(b.command(legs_cmd(now - 60, legs, still))), NackReason::late);    // > 50 ms old
  v = legs;
  v(0) = l.leg_max_m + 0.0001;
  EXPECT_EQ(reason(b.command(legs_cmd(now, v, still))), NackReason::leg_out_of_range);
  EXPECT_EQ(reason(b.command(legs_cmd(now, legs, model::Vec6::Constant(0.05)))), NackReason::too_fast);
  v = legs;
  v(2) += 0.01;  // further than a leg goes in the 100 ms timeout (3.6 mm)
  EXPECT_EQ(reason(b.command(legs_cmd(now, v, still))), NackReason::too_fast);
  EXPECT_EQ(reason(b.command(legs_cmd(now, legs, still, 1.5))), NackReason::too_strong);
  model::Vec6 far = model::home_pose(b.profile.geometry);
  far(2) += 0.2;
  EXPECT_EQ(reason(b.command(pose_cmd(now, far))), NackReason::leg_out_of_range);
  EXPECT_EQ(reason(b.command(pose_cmd(now, model::home_pose(b.profile.geometry), 1e4))), NackReason::too_strong);
  // None of them took the platform: its own controller still holds.
  b.run_ms(20);
  EXPECT_EQ(b.telemetry.back().scenario, static_cast<std::uint8_t>(protocol::ScenarioId::hold));
  EXPECT_EQ(b.telemetry.back().offboard_frame_ms, 0U);
  // Taken once; then the same frame again, or an earlier one, is out of order.
  const std::uint32_t f = b.telemetry.back().time_ms;
  const model::Vec6 here = measured_legs(b.telemetry.back());
  ASSERT_EQ(reason(b.command(legs_cmd(f, here, still))), NackReason::none);
  EXPECT_EQ(reason(b.command(legs_cmd(f, here, still))), NackReason::not_in_order);
  EXPECT_EQ(reason(b.command(legs_cmd(f - 10, here, still))), NackReason::not_in_order);
  b.run_ms(20);
  EXPECT_EQ(b.telemetry.back().offboard_frame_ms, f);
}

TEST(Offboard, ASetpointThatStopsComingEndsInASoftStopNeverAJump) {
  FwBench b;
  armed(b);
  const model::Vec6 start = measured_legs(b.telemetry.back());
  model::Vec6 target = start;
  const double speed_m_s = 0.01;
  for (int k = 0; k < 60; ++k) {  // 0.6 s at 10 mm/s, every leg out: moving when the host goes
    target.array() += speed_m_s * 0.01;
    ASSERT_EQ(reason(b.command(legs_cmd(b.telemetry.back().time_ms, target, model::Vec6::Constant(speed_m_s)))),
              NackReason::none);
    b.run_ms(10);
  }
  const std::uint32_t stops = b.telemetry.back().counters[kOffboardStops];
  const double z_moving = b.fw.estimate()(8);
  EXPECT_GT(z_moving, 0.005) << "moving up when the setpoints stop";
  // Until the timeout the last setpoint stands; then the reference ramps from where the
  // platform is, at its rate, to rest.
  double max_reference_step = 0.0;
  model::Vec6 last_ref = b.fw.reference().q;
  bool stopped = false;
  double z_3s = 0.0;
  for (int k = 0; k < 400; ++k) {
    b.run_ms(10);
    if (k == 300) z_3s = b.fw.estimate()(2);
    max_reference_step = std::fmax(max_reference_step, (b.fw.reference().q - last_ref).cwiseAbs().maxCoeff());
    last_ref = b.fw.reference().q;
    stopped = stopped || b.telemetry.back().counters[kOffboardStops] == stops + 1;
    ASSERT_EQ(b.fw.mode(), Mode::run) << k;
  }
  EXPECT_TRUE(stopped);
  EXPECT_NE(b.telemetry.back().scenario, static_cast<std::uint8_t>(protocol::ScenarioId::offboard));
  // No step of the reference larger than what 10 ms at twice the speed would give; the
  // platform at rest at the end, within a millimetre of where the ramp ends (the ramp's
  // deceleration is FL-LQR's feed-forward: without it the platform ran 3.1 mm past).
  EXPECT_LT(max_reference_step, 2 * speed_m_s * 0.01);
  EXPECT_LT(std::fabs(b.fw.reference().qdot(2)), 1e-9);
  EXPECT_LT(std::fabs(b.fw.estimate()(2) - z_3s), 0.0005) << "still over the last second";
  EXPECT_LT(std::fabs(b.fw.estimate()(2) - b.fw.reference().q(2)), 0.001);
}

TEST(Offboard, ACommandOfThePlatformsOwnTakesItBackWhereItIs) {
  FwBench b;
  armed(b);
  model::Vec6 q = model::home_pose(b.profile.geometry);
  for (int k = 0; k < 50; ++k) {
    q(2) += 0.00002;
    ASSERT_EQ(reason(b.command(pose_cmd(b.telemetry.back().time_ms, q))), NackReason::none);
    b.run_ms(10);
  }
  ASSERT_EQ(b.command(protocol::make_command(MsgType::hold)).type, MsgType::ack);
  b.run_ms(10);
  EXPECT_EQ(b.telemetry.back().scenario, static_cast<std::uint8_t>(protocol::ScenarioId::hold));
  EXPECT_NEAR(b.fw.reference().q(2), q(2), 1e-6) << "holds the pose it was commanded";
  // A hold stops a moving platform on the feedback alone (2 mm/s here): it settles there.
  b.run_ms(1500);
  EXPECT_NEAR(b.fw.estimate()(2), q(2), 0.001);
  // Disarm ends it too; the next arm starts the round trip's fields again.
  ASSERT_EQ(b.command(protocol::make_command(MsgType::disarm)).type, MsgType::ack);
  b.run_ms(20);
  ASSERT_EQ(b.command(protocol::make_command(MsgType::arm)).type, MsgType::ack);
  b.run_ms(20);
  EXPECT_EQ(b.telemetry.back().offboard_frame_ms, 0U);
  EXPECT_EQ(b.telemetry.back().scenario, static_cast<std::uint8_t>(protocol::ScenarioId::hold));
}

TEST(Offboard, TheLinkLossStopRefusesIt) {
  FwBench b;
  armed(b);
  b.heartbeats = false;
  b.run_ms(params::kLinkLossTimeoutMs + 50);
  ASSERT_NE(b.telemetry.back().link_flags & protocol::kLinkFlagStopping, 0U);
  EXPECT_EQ(
      reason(b.command(legs_cmd(b.telemetry.back().time_ms, measured_legs(b.telemetry.back()), model::Vec6::Zero()))),
      NackReason::link_lost);
}

}  // namespace
}  // namespace stewart::runtime
