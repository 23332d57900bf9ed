// Command validation: every reason, at its boundary.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "model/kinematics.hpp"
#include "runtime/command_check.hpp"
#include "support/workspace.hpp"
#include "support/command_limits.hpp"

namespace stewart::runtime {
namespace {

using protocol::NackReason;

const CommandLimits& limits() { return test::default_limits(); }

// A joint's angle computed here from the pose alone: the leg's direction, in {B} for the
// base joint and in {P} for the platform's, against the leg's direction at home.
void angles_here(const model::Vec6& q, double& base_max_rad, double& platform_max_rad) {
  model::Legs home, legs;
  model::inverse_kinematics(limits().geometry, model::home_pose(params::kDefault.geometry), home);
  model::inverse_kinematics(limits().geometry, q, legs);
  base_max_rad = platform_max_rad = 0.0;
  for (int i = 0; i < 6; ++i) {
    const model::Vec3 n =
        (q.head<3>() + legs.rotation * limits().geometry.platform[i] - limits().geometry.base[i]).normalized();
    base_max_rad = std::fmax(base_max_rad, std::acos(std::fmin(1.0, n.dot(home.unit[i]))));
    platform_max_rad =
        std::fmax(platform_max_rad, std::acos(std::fmin(1.0, (legs.rotation.transpose() * n).dot(home.unit[i]))));
  }
}

TEST(CommandCheck, HomeAndRandomWorkspacePosesAreAccepted) {
  EXPECT_EQ(check_pose(limits(), model::home_pose(params::kDefault.geometry)), NackReason::none);
  std::mt19937_64 rng(3);
  int accepted = 0;
  for (int k = 0; k < 1000; ++k) {
    const model::Vec6 q = test::random_pose(rng);
    model::Legs legs;
    model::inverse_kinematics(limits().geometry, q, legs);
    const bool inside =
        legs.length_m.minCoeff() >= limits().leg_min_m && legs.length_m.maxCoeff() <= limits().leg_max_m;
    // The assumed joint limits keep the whole sampled workspace: every pose whose legs are
    // inside the stroke has its joints inside their tilt too (the largest here are ~26 and
    // ~44 degrees, against 40 and 45).
    double base = 0, platform = 0;
    angles_here(q, base, platform);
    if (inside) {
      EXPECT_LE(base, limits().base_joint_max_rad) << k;
      EXPECT_LE(platform, limits().platform_joint_max_rad) << k;
    }
    EXPECT_EQ(check_pose(limits(), q) == NackReason::none, inside) << k;
    accepted += inside ? 1 : 0;
  }
  EXPECT_GT(accepted, 500);
}

TEST(CommandCheck, ExplainNamesTheLegFurthestOutAndByHowMuch) {
  model::Vec6 q = model::home_pose(params::kDefault.geometry);
  q(2) = 0.52;
  q(0) = 0.01;  // tilt the legs unequally, so that one is furthest out
  model::Legs legs;
  model::inverse_kinematics(limits().geometry, q, legs);
  Eigen::Index worst = 0;
  const double longest = legs.length_m.maxCoeff(&worst);
  const PoseFinding f = explain_pose(limits(), q);
  EXPECT_EQ(f.reason, NackReason::leg_out_of_range);
  EXPECT_EQ(f.limit, PoseLimit::leg_long);
  EXPECT_EQ(f.leg, static_cast<int>(worst));
  EXPECT_DOUBLE_EQ(f.value, longest);
  EXPECT_DOUBLE_EQ(f.bound, limits().leg_max_m);
  EXPECT_NEAR(f.over, longest - limits().leg_max_m, 1e-15);
  q(2) = 0.25;
  const PoseFinding low = explain_pose(limits(), q);
  EXPECT_EQ(low.limit, PoseLimit::leg_short);
  EXPECT_LT(low.value, limits().leg_min_m);
  EXPECT_STREQ(to_string(low.limit), "leg_short");
}

TEST(CommandCheck, JointTiltsAreLimitsOfTheirOwn) {
  // Far along x the legs still fit their stroke, but the base joints tilt past 40 degrees.
  model::Vec6 q = model::home_pose(params::kDefault.geometry);
  q(0) = 0.26;
  model::Legs legs;
  model::inverse_kinematics(limits().geometry, q, legs);
  ASSERT_LE(legs.length_m.maxCoeff(), limits().leg_max_m);
  ASSERT_GE(legs.length_m.minCoeff(), limits().leg_min_m);
  double base = 0, platform = 0;
  angles_here(q, base, platform);
  PoseFinding f = explain_pose(limits(), q);
  EXPECT_EQ(f.reason, NackReason::joint_out_of_range);
  // The platform's joints tilt as much as the base's under a pure translation; a tie goes
  // to the base joint, found first.
  EXPECT_EQ(f.limit, PoseLimit::base_joint);
  EXPECT_NEAR(f.value, base, 1e-12);
  EXPECT_NEAR(f.over, base - limits().base_joint_max_rad, 1e-12);
  // A yaw alone turns the platform's joints past 45 degrees first.
  q = model::home_pose(params::kDefault.geometry);
  q(5) = 1.55;
  angles_here(q, base, platform);
  f = explain_pose(limits(), q);
  EXPECT_EQ(f.limit, PoseLimit::platform_joint);
  EXPECT_NEAR(f.value, platform, 1e-12);
  EXPECT_GT(f.value, limits().platform_joint_max_rad);
  q(5) = 1.45;
  EXPECT_TRUE(explain_pose(limits(), q).ok());
  // joint_angles reports the same angles.
  double b[6], p[6];
  joint_angles(limits(), q, b, p);
  angles_here(q, base, platform);
  EXPECT_NEAR(*std::max_element(p, p + 6), platform, 1e-12);
  EXPECT_NEAR(*std::max_element(b, b + 6), base, 1e-12);
}

TEST(CommandCheck, GotoPathIsCheckedOnTheWay) {
  // The workspace is not convex. Low and yawed far either way the legs are long enough, but
  // a straight turn from one to the other passes yaw 0 at that height, where they are not.
  model::Vec6 from = model::home_pose(params::kDefault.geometry);
  from(2) = 0.28;
  model::Vec6 to = from;
  from(5) = -1.2;
  to(5) = 1.2;
  ASSERT_TRUE(explain_pose(limits(), from).ok());
  ASSERT_TRUE(explain_pose(limits(), to).ok());
  const PoseFinding f = explain_goto(limits(), from, to, 200.0);
  EXPECT_EQ(f.reason, NackReason::leg_out_of_range);
  EXPECT_EQ(f.limit, PoseLimit::leg_short);
  // The first sample out: 2 of 16 (by the model, yaw -0.9 rad at this height).
  EXPECT_DOUBLE_EQ(f.at, 2.0 / kGotoPathSamples);
  EXPECT_EQ(check_goto(limits(), from, to, 200.0), NackReason::leg_out_of_range);
  // Higher up the same turn is inside all the way.
  from(2) = to(2) = 0.34;
  EXPECT_TRUE(explain_goto(limits(), from, to, 200.0).ok());
  // A start outside (left just past a soft limit) does not stop a goto that brings it back.
  model::Vec6 past = model::home_pose(params::kDefault.geometry);
  past(2) = 0.285;
  ASSERT_FALSE(explain_pose(limits(), past).ok());
  EXPECT_TRUE(explain_goto(limits(), past, model::home_pose(params::kDefault.geometry), 10.0).ok());
}

// Every leg's change of length from one pose to another, |s(to) - s(from)|.
model::Vec6 leg_changes(const model::Vec6& from, const model::Vec6& to) {
  model::Legs a, b;
  model::inverse_kinematics(limits().geometry, from, a);
  model::inverse_kinematics(limits().geometry, to, b);
  return (b.length_m - a.length_m).cwiseAbs();
}

TEST(CommandCheck, GotoSpeedNamesTheFastestLeg) {
  const model::Vec6 from = model::home_pose(params::kDefault.geometry);
  model::Vec6 to = from;
  to(0) += 0.05;
  Eigen::Index fastest = 0;
  const double delta = leg_changes(from, to).maxCoeff(&fastest);
  const PoseFinding f = explain_goto(limits(), from, to, 0.5);
  EXPECT_EQ(f.reason, NackReason::too_fast);
  EXPECT_EQ(f.limit, PoseLimit::leg_speed);
  EXPECT_EQ(f.leg, static_cast<int>(fastest));
  EXPECT_NEAR(f.value, 1.5 * delta / 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(f.bound, limits().max_leg_speed_m_s);
}

TEST(CommandCheck, EveryLegLimitIsTheSoftLimit) {
  // Raise the platform until a leg passes the upper limit: accepted just below, refused
  // just above.
  model::Vec6 q = model::home_pose(params::kDefault.geometry);
  double lo = q(2), hi = 0.8;
  for (int k = 0; k < 60; ++k) {
    q(2) = 0.5 * (lo + hi);
    (check_pose(limits(), q) == NackReason::none ? lo : hi) = q(2);
  }
  model::Legs legs;
  q(2) = lo;
  model::inverse_kinematics(limits().geometry, q, legs);
  EXPECT_NEAR(legs.length_m.maxCoeff(), limits().leg_max_m, 1e-9);
  q(2) = hi + 1e-6;
  EXPECT_EQ(check_pose(limits(), q), NackReason::leg_out_of_range);
}

TEST(CommandCheck, NonFiniteAndImpossiblePoses) {
  model::Vec6 q = model::home_pose(params::kDefault.geometry);
  for (int i = 0; i < 6; ++i) {
    model::Vec6 bad = q;
    bad(i) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(check_pose(limits(), bad), NackReason::not_finite) << i;
    bad(i) = std::numeric_limits<double>::infinity();
    EXPECT_EQ(check_pose(limits(), bad), NackReason::not_finite) << i;
  }
  q(2) = -0.3;
  EXPECT_EQ(check_pose(limits(), q), NackReason::outside_workspace);
  q(2) = 0.35;
  q(3) = 1.6;
  EXPECT_EQ(check_pose(limits(), q), NackReason::outside_workspace);
}

TEST(CommandCheck, GotoSpeedBoundary) {
  const model::Vec6 from = model::home_pose(params::kDefault.geometry);
  model::Vec6 to = from;
  to(2) += 0.02;
  const double t_min = 1.5 * leg_changes(from, to).maxCoeff() / limits().max_leg_speed_m_s;
  EXPECT_EQ(check_goto(limits(), from, to, t_min * 1.001), NackReason::none);
  EXPECT_EQ(check_goto(limits(), from, to, t_min * 0.999), NackReason::too_fast);
  EXPECT_EQ(check_goto(limits(), from, to, 0.0), NackReason::bad_argument);
  EXPECT_EQ(check_goto(limits(), from, to, -1.0), NackReason::bad_argument);
  EXPECT_EQ(check_goto(limits(), from, to, std::nan("")), NackReason::not_finite);
  // The loaded speed: 46 mm/s less the bridge drop.
  EXPECT_NEAR(limits().max_leg_speed_m_s, 0.046 * 9.5 / 12.0, 1e-12);
}

TEST(CommandCheck, StreamPointLegRates) {
  const model::Vec6 q = model::home_pose(params::kDefault.geometry);
  model::Vec6 qdot = model::Vec6::Zero();
  EXPECT_EQ(check_stream_point(limits(), q, qdot, qdot), NackReason::none);
  // At home a vertical rate moves every leg by about sin(elevation) of it.
  qdot(2) = 0.02;
  EXPECT_EQ(check_stream_point(limits(), q, qdot, model::Vec6::Zero()), NackReason::none);
  qdot(2) = 0.2;
  EXPECT_EQ(check_stream_point(limits(), q, qdot, model::Vec6::Zero()), NackReason::too_fast);
  qdot.setZero();
  model::Vec6 qddot = model::Vec6::Zero();
  qddot(4) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(check_stream_point(limits(), q, qdot, qddot), NackReason::not_finite);
}

}  // namespace
}  // namespace stewart::runtime
