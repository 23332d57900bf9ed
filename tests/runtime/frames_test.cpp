// The user's frames in the firmware (model/frames.hpp, docs/frames.md): parameters set only
// when not moving, commands judged where the platform would be, a goto in the work frame, a
// rotation about an off-centre pivot, and telemetry that shows the frames and the pose in them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <initializer_list>

#include "model/frames.hpp"
#include "params/param_table.hpp"
#include "support/fw_bench.hpp"
#include "support/workspace.hpp"

namespace stewart::runtime {
namespace {

using protocol::MsgType;
using protocol::NackReason;
using test::FwBench;

std::uint16_t id_of(const char* name) {
  const params::ParamInfo* p = params::find_param(name);
  EXPECT_NE(p, nullptr) << name;
  return p == nullptr ? 0 : p->id;
}

void set(FwBench& b, const char* name, double v) {
  const protocol::Reply r = b.param_set(id_of(name), v);
  ASSERT_EQ(r.type, MsgType::ack) << name << " " << protocol::to_string(r.reason);
}

void arm(FwBench& b) {
  ASSERT_EQ(b.command(protocol::make_command(MsgType::arm)).type, MsgType::ack);
  b.run_ms(50);
  ASSERT_EQ(b.fw.mode(), Mode::run);
}

// A bench booted to IDLE, these parameters set, and armed.
struct Setting {
  const char* name;
  double value;
};
void boot_set_arm(FwBench& b, std::initializer_list<Setting> settings) {
  ASSERT_TRUE(b.boot_to_idle());
  for (const Setting& s : settings) ASSERT_NO_FATAL_FAILURE(set(b, s.name, s.value));
  ASSERT_NO_FATAL_FAILURE(arm(b));
}

// The estimate's pose in the frames telemetry reports, as the host computes it
// (station::pose_user, the same conversion).
model::Vec6 pose_user(const protocol::Telemetry& t, const protocol::Frames& f) {
  model::Vec6 q;
  for (int i = 0; i < 6; ++i) q(i) = t.estimate[i];
  return model::UserFrames(model::frame_params(f.frames)).to_user(q);
}

// Runs until a frames report has come (ten a second) and returns it.
protocol::Frames next_frames(FwBench& b) {
  b.frames.clear();
  for (int ms = 0; ms < 110 && b.frames.empty(); ++ms) b.tick();
  EXPECT_FALSE(b.frames.empty()) << "no frames report in 110 ms";
  return b.frames.empty() ? protocol::Frames{} : b.frames.back();
}

TEST(Frames, SetInIdleRefusedWhileRunningAndShownInTelemetry) {
  FwBench b;
  ASSERT_TRUE(b.boot_to_idle());
  set(b, "work_z_m", 0.02);
  set(b, "pivot_x_m", 0.1);
  EXPECT_EQ(b.param_set(id_of("work_x_m"), 1.5).reason, NackReason::out_of_range);
  EXPECT_EQ(b.param_set(id_of("tool_yaw_rad"), NAN).reason, NackReason::not_finite);
  arm(b);
  const protocol::Reply moving = b.param_set(id_of("work_z_m"), 0.05);
  EXPECT_EQ(moving.reason, NackReason::wrong_mode);
  const protocol::Frames f = next_frames(b);
  EXPECT_FLOAT_EQ(f.frames[2], 0.02F);  // work z, unchanged by the refused set
  EXPECT_FLOAT_EQ(f.frames[12], 0.1F);  // pivot x
  EXPECT_FLOAT_EQ(f.frames[0], 0.0F);
  // Never in a step that sends the timing message (the slow step's longest).
  for (const protocol::Timing& m : b.timing) EXPECT_NE(m.time_ms, f.time_ms);
  // The pose in them, as the host computes it, is the estimate's, converted.
  const protocol::Telemetry& t = b.telemetry.back();
  const model::Vec6 expected = b.fw.frames().to_user(b.fw.estimate().head<6>());
  EXPECT_LT((pose_user(t, f) - expected).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_NEAR(pose_user(t, f)(2), b.fw.estimate()(2) - 0.02, 1e-4);
}

// With the defaults telemetry's frames are all zero, and the pose in them is the estimate
// itself, bit for bit.
TEST(Frames, DefaultsShowTheEstimateAsTheUserPose) {
  FwBench b;
  ASSERT_TRUE(b.boot_to_idle());
  const protocol::Frames f = next_frames(b);
  for (float v : f.frames) EXPECT_EQ(v, 0.0F);
  const protocol::Telemetry& t = b.telemetry.back();
  for (int i = 0; i < 6; ++i) EXPECT_EQ(pose_user(t, f)(i), static_cast<double>(t.estimate[i])) << i;
}

TEST(Frames, AGotoIsInTheWorkFrameAndJudgedWhereThePlatformWouldBe) {
  FwBench b;
  ASSERT_NO_FATAL_FAILURE(boot_set_arm(b, {{"work_z_m", 0.02}, {"work_yaw_rad", 0.1}}));
  const model::Vec6 target = test::make_pose(0.01, -0.01, 0.32, 0.03, -0.02, 0.05);
  ASSERT_EQ(b.command(b.goto_cmd(target, 4000)).type, MsgType::ack);
  b.run_ms(8000);
  EXPECT_EQ(b.fw.faults(), 0U);
  const model::Vec6 platform = b.fw.frames().to_platform(target);
  EXPECT_NEAR(platform(2), 0.34, 1e-3);  // the work frame's 20 mm, and a little from the tilts
  // Settled as the base-frame goto of ArmGotoTracksAndDisarmStops is: within 3 mm and 10 mrad.
  EXPECT_LT((b.pose - platform).head<3>().cwiseAbs().maxCoeff(), 3e-3);
  EXPECT_LT((b.pose - platform).tail<3>().cwiseAbs().maxCoeff(), 1e-2);
  EXPECT_LT((pose_user(b.telemetry.back(), next_frames(b)) - target).head<3>().cwiseAbs().maxCoeff(), 3e-3);
}

// A pose the platform reaches in its own frame but not 200 mm higher (its reach up is 172 mm): refused with the leg
// that would be too long, and nothing changes. The same holds for a streamed point.
TEST(Frames, APoseOutsideOnceInTheWorkFrameIsRefused) {
  FwBench b;
  ASSERT_NO_FATAL_FAILURE(boot_set_arm(b, {{"work_z_m", 0.2}}));
  const model::Vec6 target = test::make_pose(0.0, 0.0, 0.33, 0.0, 0.0, 0.0);
  ASSERT_EQ(check_pose(make_command_limits(b.profile), target), NackReason::none);  // inside, unframed
  const model::Vec6 before = b.fw.reference().q;
  EXPECT_EQ(b.command(b.goto_cmd(target, 4000)).reason, NackReason::leg_out_of_range);
  protocol::Command sp = protocol::make_command(MsgType::stream_point);
  sp.t_ms = 100;
  for (int i = 0; i < 6; ++i) sp.pose[i] = static_cast<float>(target(i));
  EXPECT_EQ(b.command(sp).reason, NackReason::leg_out_of_range);
  b.run_ms(100);
  EXPECT_EQ(b.fw.generator().scenario(), control::Scenario::hold);
  EXPECT_LT((b.fw.reference().q - before).cwiseAbs().maxCoeff(), 1e-9);
  // 200 mm lower in the user's frame is the same platform pose: accepted.
  model::Vec6 lower = target;
  lower(2) -= 0.2;
  EXPECT_EQ(b.command(b.goto_cmd(lower, 2000)).type, MsgType::ack);
}

// The closing note's figure: a pitch of 0.1 rad about a pivot 100 mm off the platform's
// centre and 50 mm above it. The reference keeps the pivot where it is (to the float32 the
// goto's target travels in: its resolution at 0.3 m is 3e-8 m), the platform's origin swings
// about 11 mm, and the pivot's true position stays within 1 mm (0.43 mm on this bench, whose
// plant is the firmware's own kinematics: the SIL's figure is in docs/frames.md).
TEST(Frames, ARotationAboutAnOffCentrePivotLeavesThePivotInPlace) {
  FwBench b;
  ASSERT_NO_FATAL_FAILURE(boot_set_arm(b, {{"pivot_x_m", 0.1}, {"pivot_z_m", 0.05}}));
  const model::UserFrames& frames = b.fw.frames();
  const model::Vec6 start = frames.to_user(b.fw.reference().q);
  const model::Vec3 pivot0 = frames.pivot_in_base(b.fw.reference().q);
  model::Vec6 target = start;
  target(4) += 0.1;
  ASSERT_EQ(b.command(b.goto_cmd(target, 4000)).type, MsgType::ack);
  double reference_error = 0.0, true_error = 0.0, origin_travel = 0.0;
  for (int ms = 0; ms < 6000; ++ms) {
    b.tick();
    reference_error = std::fmax(reference_error, (frames.pivot_in_base(b.fw.reference().q) - pivot0).norm());
    true_error = std::fmax(true_error, (frames.pivot_in_base(b.pose) - pivot0).norm());
    origin_travel = std::fmax(origin_travel, (b.fw.reference().q - start).head<3>().norm());
  }
  EXPECT_EQ(b.fw.faults(), 0U);
  EXPECT_LT(reference_error, 1e-7);
  EXPECT_GT(origin_travel, 0.009);
  EXPECT_LT(true_error, 1e-3);
  EXPECT_LT((frames.pivot_in_base(b.pose) - pivot0).norm(), 0.5e-3);  // settled
  EXPECT_NEAR(b.pose(4), 0.1 + start(4), 1e-2);
  std::printf("pivot error: reference %.3g m, true max %.2f mm, settled %.2f mm; origin travel %.1f mm\n",
              reference_error, true_error * 1e3, (frames.pivot_in_base(b.pose) - pivot0).norm() * 1e3,
              origin_travel * 1e3);
}

}  // namespace
}  // namespace stewart::runtime
