#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "model/geometry.hpp"
#include "model/kinematics.hpp"
#include "model/rotation.hpp"
#include "params/profile.hpp"
#include "support/alloc_guard.hpp"
#include "support/workspace.hpp"

namespace {

using namespace stewart::model;
using stewart::params::kDefault;

using stewart::test::make_pose;

Vec6 lengths(const JointGeometry& g, const Vec6& q) {
  Legs legs;
  inverse_kinematics(g, q, legs);
  return legs.length_m;
}

TEST(InverseKinematics, HandComputedLengths) {
  const JointGeometry g = make_geometry(kDefault.geometry);
  // Computed by hand from l_i = t + R p_i - b_i with the joint angles of docs/architecture.md 5
  // (e.g. leg 1 at x = 0.05: l = (-0.015372, -0.034442, 0.32), |l| = 0.322215).
  struct Case {
    Vec6 q;
    double s[6];
  };
  const Case cases[] = {
      {make_pose(0, 0, 0.32, 0, 0, 0), {0.328419963, 0.328419963, 0.328419963, 0.328419963, 0.328419963, 0.328419963}},
      {make_pose(0.05, 0, 0.32, 0, 0, 0),
       {0.322215038, 0.322215038, 0.341483538, 0.332634152, 0.332634152, 0.341483538}},
      {make_pose(0, 0, 0.4, 0, 0, 0.15),
       {0.403563984, 0.411589696, 0.403563984, 0.411589696, 0.403563984, 0.411589696}},
      {make_pose(0.02, -0.03, 0.38, 0.1, -0.05, 0.2),
       {0.378706999, 0.403152758, 0.405962759, 0.401634640, 0.369223872, 0.383458625}},
  };
  for (const Case& c : cases) {
    const Vec6 s = lengths(g, c.q);
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(s(i), c.s[i], 1e-9) << "leg " << i;
  }
}

// Central differences with h = 1e-6 have truncation error ~h^2 * |s'''| ~ 1e-12 and
// rounding ~1e-16 / h = 1e-10: 1e-8 is a safe bound for these O(1) derivatives.
constexpr double kFdStep = 1e-6;
constexpr double kFdTol = 1e-8;

TEST(LegJacobian, MatchesFiniteDifferencesOfTwistMotion) {
  const JointGeometry g = make_geometry(kDefault.geometry);
  std::mt19937_64 rng(1);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec6 q = stewart::test::random_pose(rng);
    const Vec6 nu = stewart::test::random_twist(rng, 0.1, 1.0);
    Legs legs;
    inverse_kinematics(g, q, legs);
    // Move the platform along nu: t += v h, R = exp([w] h) R; measure the leg lengths.
    const auto moved = [&](double h) {
      const Mat3 r = Eigen::AngleAxisd(nu.tail<3>().norm() * h, nu.tail<3>().normalized()).toRotationMatrix() *
                     rotation(q.tail<3>());
      Vec6 s;
      for (int i = 0; i < 6; ++i) {
        s(i) = (q.head<3>() + nu.head<3>() * h + r * g.platform[i] - g.base[i]).norm();
      }
      return s;
    };
    const Vec6 fd = (moved(kFdStep) - moved(-kFdStep)) / (2 * kFdStep);
    EXPECT_LT((legs.jacobian * nu - fd).cwiseAbs().maxCoeff(), kFdTol) << "trial " << trial;
  }
}

TEST(LegJacobian, PoseJacobianMatchesFiniteDifferences) {
  const JointGeometry g = make_geometry(kDefault.geometry);
  std::mt19937_64 rng(2);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec6 q = stewart::test::random_pose(rng);
    Legs legs;
    inverse_kinematics(g, q, legs);
    const Mat6 analytic = leg_pose_jacobian(legs, q.tail<3>());
    for (int k = 0; k < 6; ++k) {
      Vec6 dq = Vec6::Zero();
      dq(k) = kFdStep;
      const Vec6 fd = (lengths(g, q + dq) - lengths(g, q - dq)) / (2 * kFdStep);
      EXPECT_LT((analytic.col(k) - fd).cwiseAbs().maxCoeff(), kFdTol) << "column " << k;
    }
  }
}

TEST(EulerMaps, OmegaMatchesRotationDerivative) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ang(-1.2, 1.2);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 r(ang(rng), ang(rng), ang(rng));
    const Vec3 rdot(ang(rng), ang(rng), ang(rng));
    const Mat3 rdot_fd = (rotation(r + kFdStep * rdot) - rotation(r - kFdStep * rdot)) / (2 * kFdStep);
    // [omega]x = Rdot R^T in {B}; [omega_p]x = R^T Rdot in {P}.
    const Mat3 wb = rdot_fd * rotation(r).transpose();
    const Mat3 wp = rotation(r).transpose() * rdot_fd;
    const Vec3 omega_b(wb(2, 1), wb(0, 2), wb(1, 0));
    const Vec3 omega_p(wp(2, 1), wp(0, 2), wp(1, 0));
    EXPECT_LT((euler_to_omega_base(r) * rdot - omega_b).norm(), kFdTol);
    EXPECT_LT((euler_to_omega_platform(r) * rdot - omega_p).norm(), kFdTol);
    EXPECT_LT((euler_to_omega_platform(r) - rotation(r).transpose() * euler_to_omega_base(r)).cwiseAbs().maxCoeff(),
              1e-15);
  }
}

TEST(EulerMaps, PartialsAndRateMatchFiniteDifferences) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> ang(-1.2, 1.2);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 r(ang(rng), ang(rng), ang(rng));
    const Vec3 rdot(ang(rng), ang(rng), ang(rng));
    for (int k = 0; k < 3; ++k) {
      Vec3 dr = Vec3::Zero();
      dr(k) = kFdStep;
      const Mat3 fd_b = (euler_to_omega_base(r + dr) - euler_to_omega_base(r - dr)) / (2 * kFdStep);
      const Mat3 fd_p = (euler_to_omega_platform(r + dr) - euler_to_omega_platform(r - dr)) / (2 * kFdStep);
      EXPECT_LT((euler_to_omega_base_partial(r, k) - fd_b).cwiseAbs().maxCoeff(), kFdTol);
      EXPECT_LT((euler_to_omega_platform_partial(r, k) - fd_p).cwiseAbs().maxCoeff(), kFdTol);
    }
    const Mat3 fd_rate =
        (euler_to_omega_base(r + kFdStep * rdot) - euler_to_omega_base(r - kFdStep * rdot)) / (2 * kFdStep);
    EXPECT_LT((euler_to_omega_base_rate(r, rdot) - fd_rate).cwiseAbs().maxCoeff(), kFdTol);
  }
}

TEST(WrapAngle, IntoHalfOpenInterval) {
  constexpr double kPi = 3.14159265358979323846;
  EXPECT_DOUBLE_EQ(wrap_angle(0.5), 0.5);
  EXPECT_NEAR(wrap_angle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(-kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(2 * kPi + 0.1), 0.1, 1e-12);
  EXPECT_NEAR(wrap_angle(-7.0), -7.0 + 2 * kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(1e9), std::remainder(1e9, 2 * kPi), 1e-6);
  EXPECT_TRUE(std::isnan(wrap_angle(NAN)));
}

TEST(InverseKinematics, AllocatesNothing) {
  const JointGeometry g = make_geometry(kDefault.geometry);
  Legs legs;
  stewart::test::AllocGuard guard;
  for (int i = 0; i < 100; ++i) inverse_kinematics(g, home_pose(kDefault.geometry), legs);
  EXPECT_EQ(guard.count(), 0U);
}

}  // namespace
