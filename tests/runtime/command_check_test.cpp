// Command validation: every reason, at its boundary.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "model/kinematics.hpp"
#include "runtime/command_check.hpp"
#include "support/workspace.hpp"

namespace stewart::runtime {
namespace {

using protocol::NackReason;

const CommandLimits& limits() {
  static const CommandLimits l = make_command_limits(params::kDefault);
  return l;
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
    EXPECT_EQ(check_pose(limits(), q) == NackReason::none, inside) << k;
    accepted += inside ? 1 : 0;
  }
  EXPECT_GT(accepted, 500);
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
  model::Legs a, b;
  model::inverse_kinematics(limits().geometry, from, a);
  model::inverse_kinematics(limits().geometry, to, b);
  const double t_min = 1.5 * (b.length_m - a.length_m).cwiseAbs().maxCoeff() / limits().max_leg_speed_m_s;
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
