// "How far can I go?": the reach along a direction, at the command check's own edge.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "model/kinematics.hpp"
#include "runtime/workspace_query.hpp"
#include "support/command_limits.hpp"

namespace stewart::runtime {
namespace {

using protocol::NackReason;

const CommandLimits& limits() { return test::default_limits(); }

model::Vec6 home() { return model::home_pose(params::kDefault.geometry); }

model::Vec6 axis(int i, double sign = 1.0) {
  model::Vec6 d = model::Vec6::Zero();
  d(i) = sign;
  return d;
}

constexpr double kTol = 1e-6;

// The edge itself: accepted at the distance, refused one tolerance further.
void expect_at_the_edge(const model::Vec6& from, const model::Vec6& dir, const Reach& r) {
  const model::Vec6 unit = dir.normalized();
  EXPECT_TRUE(explain_pose(limits(), from + r.distance * unit).ok());
  EXPECT_FALSE(explain_pose(limits(), from + (r.distance + 2 * kTol) * unit).ok());
}

TEST(WorkspaceQuery, UpwardsALegReachesItsStroke) {
  const Reach r = reach_along(limits(), home(), axis(2), 0.5, 1e-3, kTol);
  ASSERT_TRUE(r.valid);
  EXPECT_TRUE(r.limited);
  EXPECT_EQ(r.stop.limit, PoseLimit::leg_long);
  expect_at_the_edge(home(), axis(2), r);
  // Straight up every leg is the same: at the edge each is the soft maximum.
  model::Legs legs;
  model::Vec6 q = home();
  q(2) += r.distance;
  model::inverse_kinematics(limits().geometry, q, legs);
  EXPECT_NEAR(legs.length_m.maxCoeff(), limits().leg_max_m, 1e-5);
}

// In the user's frames: a raised work frame leaves a translation's reach as it is (the
// platform moves as far), and a pivot 100 mm off the centre changes a pitch's (the platform's
// origin swings as it turns: 0.23 rad about the centre, 0.73 about this pivot, whose arc
// carries the platform away from the joint limit that stops the other). At the edge, the pose
// the platform would take is the check's edge.
TEST(WorkspaceQuery, InTheUsersFramesEachPoseIsJudgedWhereThePlatformWouldBe) {
  model::FrameParams raised;
  raised.work_m[2] = 0.02;
  const model::UserFrames work(raised);
  const Reach base_up = reach_along(limits(), home(), axis(2), 0.5, 1e-3, kTol);
  const Reach user_up = reach_along(limits(), work.to_user(home()), axis(2), 0.5, 1e-3, kTol, &work);
  EXPECT_NEAR(user_up.distance, base_up.distance, 2 * kTol);
  EXPECT_EQ(user_up.stop.limit, PoseLimit::leg_long);
  model::FrameParams off;
  off.pivot_m[0] = 0.1;
  const model::UserFrames pivot(off);
  const model::Vec6 from = pivot.to_user(home());
  const Reach about_centre = reach_along(limits(), home(), axis(4), 1.0, 1e-2, kTol);
  const Reach about_pivot = reach_along(limits(), from, axis(4), 1.0, 1e-2, kTol, &pivot);
  ASSERT_TRUE(about_pivot.valid && about_pivot.limited);
  EXPECT_GT(std::fabs(about_pivot.distance - about_centre.distance), 0.1);
  model::Vec6 edge = from;
  edge(4) += about_pivot.distance;
  EXPECT_TRUE(explain_pose(limits(), pivot.to_platform(edge)).ok());
  edge(4) += 2 * kTol;
  EXPECT_FALSE(explain_pose(limits(), pivot.to_platform(edge)).ok());
}

TEST(WorkspaceQuery, SidewaysAndYawedTheJointsLimitFirst) {
  const Reach x = reach_along(limits(), home(), axis(0), 0.5, 1e-3, kTol);
  EXPECT_EQ(x.stop.limit, PoseLimit::base_joint);
  EXPECT_NEAR(x.stop.value, limits().base_joint_max_rad, 1e-4);
  expect_at_the_edge(home(), axis(0), x);
  const Reach yaw = reach_along(limits(), home(), axis(5, -1.0), 3.0, 1e-2, kTol);
  EXPECT_EQ(yaw.stop.limit, PoseLimit::platform_joint);
  expect_at_the_edge(home(), axis(5, -1.0), yaw);
  // The model's figures (docs/workspace.md): 240 mm along x and 86.4 degrees of yaw.
  EXPECT_NEAR(x.distance, 0.240, 0.002);
  EXPECT_NEAR(yaw.distance, 1.508, 0.003);
}

TEST(WorkspaceQuery, AMixedDirectionIsNormalised) {
  model::Vec6 d = model::Vec6::Zero();
  d(0) = 3.0;
  d(1) = 4.0;
  const Reach r = reach_along(limits(), home(), d, 0.5, 1e-3, kTol);
  ASSERT_TRUE(r.valid);
  expect_at_the_edge(home(), d, r);
}

TEST(WorkspaceQuery, NotLimitedBeforeTheMaximum) {
  const Reach r = reach_along(limits(), home(), axis(1), 0.05, 1e-3, kTol);
  EXPECT_TRUE(r.valid);
  EXPECT_FALSE(r.limited);
  EXPECT_DOUBLE_EQ(r.distance, 0.05);
  EXPECT_TRUE(r.stop.ok());
}

TEST(WorkspaceQuery, ARefusedStartReachesNothing) {
  model::Vec6 q = home();
  q(2) = 0.6;
  const Reach r = reach_along(limits(), q, axis(0), 0.1, 1e-3, kTol);
  EXPECT_TRUE(r.valid);
  EXPECT_TRUE(r.limited);
  EXPECT_EQ(r.distance, 0.0);
  EXPECT_EQ(r.stop.reason, NackReason::leg_out_of_range);
}

TEST(WorkspaceQuery, BadArgumentsAreRefused) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(reach_along(limits(), home(), model::Vec6::Zero(), 0.1, 1e-3, kTol).valid);
  EXPECT_EQ(reach_along(limits(), home(), model::Vec6::Zero(), 0.1, 1e-3, kTol).stop.reason, NackReason::bad_argument);
  EXPECT_EQ(reach_along(limits(), home(), axis(0), nan, 1e-3, kTol).stop.reason, NackReason::not_finite);
  EXPECT_EQ(reach_along(limits(), home(), axis(0) * nan, 0.1, 1e-3, kTol).stop.reason, NackReason::not_finite);
  EXPECT_FALSE(reach_along(limits(), home(), axis(0), 0.1, 0.0, kTol).valid);
  EXPECT_FALSE(reach_along(limits(), home(), axis(0), -0.1, 1e-3, kTol).valid);
  EXPECT_FALSE(reach_along(limits(), home(), axis(0), 0.1, 1e-3, 0.0).valid);
  model::Vec6 q = home();
  q(3) = nan;
  EXPECT_EQ(reach_along(limits(), q, axis(0), 0.1, 1e-3, kTol).stop.reason, NackReason::not_finite);
}

TEST(WorkspaceQuery, TheSearchIsBounded) {
  // A billion steps asked for: lengthened to kMaxReachSteps, and still at the edge.
  const Reach r = reach_along(limits(), home(), axis(2), 1.0, 1e-9, kTol);
  EXPECT_TRUE(r.limited);
  expect_at_the_edge(home(), axis(2), r);
}

}  // namespace
}  // namespace stewart::runtime
