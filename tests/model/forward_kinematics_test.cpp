#include "model/forward_kinematics.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "model/kinematics.hpp"
#include "support/alloc_guard.hpp"
#include "support/workspace.hpp"

namespace {

using namespace stewart::model;
using stewart::params::kDefault;

TEST(ForwardKinematics, HundredThousandRandomPosesFromHome) {
  const JointGeometry g = make_geometry(kDefault.geometry);
  const Vec6 home = home_pose(kDefault.geometry);
  std::mt19937_64 rng(2026);
  int histogram[64] = {};
  double worst_residual = 0.0, worst_pose_error = 0.0;
  int failures = 0;
  constexpr int kPoses = 100000;
  for (int k = 0; k < kPoses; ++k) {
    const Vec6 q = stewart::test::random_pose(rng);
    Legs legs;
    inverse_kinematics(g, q, legs);
    const FkResult r = forward_kinematics(g, kDefault.fk, legs.length_m, home);
    if (!r.converged()) {
      ++failures;
      continue;
    }
    ++histogram[r.iterations < 63 ? r.iterations : 63];
    worst_residual = std::fmax(worst_residual, r.residual_m);
    worst_pose_error = std::fmax(worst_pose_error, (r.pose - q).cwiseAbs().maxCoeff());
  }
  EXPECT_EQ(failures, 0);
  EXPECT_LE(worst_residual, 1e-9);
  EXPECT_LE(worst_pose_error, 1e-8);
  std::printf("fk: %d poses, worst residual %.3g m, worst pose error %.3g\nfk iterations:", kPoses, worst_residual,
              worst_pose_error);
  for (int i = 0; i < 64; ++i) {
    if (histogram[i] != 0) std::printf(" %d:%d", i, histogram[i]);
  }
  std::printf("\n");
}

TEST(ForwardKinematics, ImpossibleLengthsDoNotConverge) {
  const JointGeometry g = make_geometry(kDefault.geometry);
  const Vec6 home = home_pose(kDefault.geometry);
  // Legs 1 and 2 share nearly the same base and platform sides: one very long and one very
  // short cannot both be met; neither can all legs at 5 cm or at 3 m with one at 0.3 m.
  Vec6 a;
  a << 0.60, 0.20, 0.33, 0.33, 0.33, 0.33;
  Vec6 b = Vec6::Constant(0.05);
  Vec6 c = Vec6::Constant(3.0);
  c(0) = 0.3;
  for (const Vec6& s : {a, b, c}) {
    const FkResult r = forward_kinematics(g, kDefault.fk, s, home);
    EXPECT_FALSE(r.converged()) << s.transpose() << " gave pose " << r.pose.transpose();
    EXPECT_GT(r.residual_m, 1e-6);
    EXPECT_LE(r.iterations, kDefault.fk.max_iterations);
  }
}

TEST(ForwardKinematics, BadInputIsRejectedWithoutIterating) {
  const JointGeometry g = make_geometry(kDefault.geometry);
  const Vec6 home = home_pose(kDefault.geometry);
  Vec6 s = Vec6::Constant(0.33);
  s(3) = NAN;
  EXPECT_EQ(forward_kinematics(g, kDefault.fk, s, home).status, FkStatus::invalid_input);
  s(3) = -0.1;
  EXPECT_EQ(forward_kinematics(g, kDefault.fk, s, home).status, FkStatus::invalid_input);
  s(3) = 0.33;
  Vec6 guess = home;
  guess(0) = INFINITY;
  EXPECT_EQ(forward_kinematics(g, kDefault.fk, s, guess).status, FkStatus::invalid_input);
}

TEST(ForwardKinematics, MirrorPoseIsRejected) {
  const JointGeometry g = make_geometry(kDefault.geometry);
  Legs legs;
  inverse_kinematics(g, home_pose(kDefault.geometry), legs);
  // The platform reflected through the base plane has the same leg lengths.
  Vec6 below = home_pose(kDefault.geometry);
  below(2) = -below(2);
  const FkResult r = forward_kinematics(g, kDefault.fk, legs.length_m, below);
  EXPECT_EQ(r.status, FkStatus::mirror_solution);
}

TEST(ForwardKinematics, AllocatesNothing) {
  const JointGeometry g = make_geometry(kDefault.geometry);
  Vec6 s = Vec6::Constant(0.36);
  stewart::test::AllocGuard guard;
  const FkResult r = forward_kinematics(g, kDefault.fk, s, home_pose(kDefault.geometry));
  EXPECT_TRUE(r.converged());
  EXPECT_EQ(guard.count(), 0U);
}

}  // namespace
