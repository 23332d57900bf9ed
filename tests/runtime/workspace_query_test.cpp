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
