// The user's frames (model/frames.hpp): defaults that copy bit for bit, conversions that
// invert each other, a pivot that a rotation leaves in place, a tool frame whose orientation
// is the one commanded, rates and accelerations that are the derivatives of the poses, and
// the relative moves.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "model/frames.hpp"
#include "model/rotation.hpp"
#include "support/workspace.hpp"

namespace {

using namespace stewart::model;
using stewart::test::make_pose;

FrameParams lab_frames() {
  FrameParams f;
  const double work_m[3] = {0.03, -0.02, 0.05}, work_rad[3] = {0.02, -0.03, 0.4};
  const double tool_m[3] = {0.01, 0.04, 0.12}, tool_rad[3] = {0.1, 0.05, -0.7};
  const double pivot_m[3] = {0.08, -0.05, 0.15};
  for (int i = 0; i < 3; ++i) {
    f.work_m[i] = work_m[i];
    f.work_rad[i] = work_rad[i];
    f.tool_m[i] = tool_m[i];
    f.tool_rad[i] = tool_rad[i];
    f.pivot_m[i] = pivot_m[i];
  }
  return f;
}

bool same_bits(const Vec6& a, const Vec6& b) { return std::memcmp(a.data(), b.data(), sizeof(double) * 6) == 0; }

TEST(Frames, DefaultsCopyBitForBit) {
  const UserFrames f;
  EXPECT_TRUE(f.identity());
  // Values whose round trip through a rotation would not come back exact.
  const Vec6 q = make_pose(0.0123456789, -0.0987654321, 0.3333333333, 0.1111111111, -0.2222222222, 1.4142135623);
  EXPECT_TRUE(same_bits(f.to_platform(q), q));
  EXPECT_TRUE(same_bits(f.to_user(q), q));
  const PoseMotion m{q, q * 0.3, q * -0.7};
  const PoseMotion out = f.to_platform(m);
  EXPECT_TRUE(same_bits(out.q, m.q) && same_bits(out.qdot, m.qdot) && same_bits(out.qddot, m.qddot));
}

TEST(Frames, AnyFrameIsNotTheIdentity) {
  for (int k = 0; k < 15; ++k) {
    FrameParams p;
    double* parts[5] = {p.work_m, p.work_rad, p.tool_m, p.tool_rad, p.pivot_m};
    parts[k / 3][k % 3] = 1e-9;
    EXPECT_FALSE(UserFrames(p).identity()) << k;
  }
}

TEST(Frames, EulerOfRotationInvertsIt) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-3.1, 3.1), pitch(-1.55, 1.55);
  for (int k = 0; k < 500; ++k) {
    const Vec3 r(angle(rng), pitch(rng), angle(rng));
    EXPECT_LT((euler_of(rotation(r)) - r).cwiseAbs().maxCoeff(), 1e-9) << k;
  }
  // At pitch 90 degrees roll and yaw share an axis: the rotation, not the angles, comes back.
  const Vec3 locked(0.3, kPi / 2, -0.4);
  const Vec3 r = euler_of(rotation(locked));
  EXPECT_TRUE(r.allFinite());
  EXPECT_LT((rotation(r) - rotation(locked)).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(Frames, ToUserInvertsToPlatform) {
  const UserFrames f(lab_frames());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> m(-0.1, 0.1), a(-0.5, 0.5);
  for (int k = 0; k < 200; ++k) {
    const Vec6 u = make_pose(m(rng), m(rng), 0.3 + m(rng), a(rng), a(rng), a(rng));
    EXPECT_LT((f.to_user(f.to_platform(u)) - u).cwiseAbs().maxCoeff(), 1e-12) << k;
  }
}

// The defining property of the pivot: a rotation alone does not move it, and it sits at
// t + c_T in the work frame.
TEST(Frames, RotationsTurnAboutThePivot) {
  const FrameParams p = lab_frames();
  const UserFrames f(p);
  const Vec6 still = make_pose(0.01, 0.02, 0.25, 0, 0, 0);
  const Vec3 pivot = f.pivot_in_base(f.to_platform(still));
  const Mat3 rt_t = rotation(Vec3(p.tool_rad[0], p.tool_rad[1], p.tool_rad[2])).transpose();
  const Vec3 pivot_tool =
      rt_t * (Vec3(p.pivot_m[0], p.pivot_m[1], p.pivot_m[2]) - Vec3(p.tool_m[0], p.tool_m[1], p.tool_m[2]));
  const Vec3 expected = Vec3(p.work_m[0], p.work_m[1], p.work_m[2]) +
                        rotation(Vec3(p.work_rad[0], p.work_rad[1], p.work_rad[2])) * (still.head<3>() + pivot_tool);
  EXPECT_LT((pivot - expected).cwiseAbs().maxCoeff(), 1e-12);
  for (double roll : {-0.2, 0.1})
    for (double yaw : {-0.6, 0.3}) {
      Vec6 turned = still;
      turned.tail<3>() = Vec3(roll, 0.15, yaw);
      EXPECT_LT((f.pivot_in_base(f.to_platform(turned)) - pivot).cwiseAbs().maxCoeff(), 1e-12);
      // The platform's origin did move (the pivot is off it): a real test of the pivot.
      EXPECT_GT((f.to_platform(turned) - f.to_platform(still)).head<3>().norm(), 0.01);
    }
}

// The tool frame's orientation in the base is the work frame's times the one commanded.
TEST(Frames, ToolOrientationIsTheCommandedOne) {
  const FrameParams p = lab_frames();
  const UserFrames f(p);
  const Vec6 u = make_pose(0.0, 0.01, 0.3, 0.05, -0.1, 0.2);
  const Mat3 platform = rotation(f.to_platform(u).tail<3>());
  const Mat3 tool_in_base = platform * rotation(Vec3(p.tool_rad[0], p.tool_rad[1], p.tool_rad[2]));
  const Mat3 commanded = rotation(Vec3(p.work_rad[0], p.work_rad[1], p.work_rad[2])) * rotation(u.tail<3>());
  EXPECT_LT((tool_in_base - commanded).cwiseAbs().maxCoeff(), 1e-12);
}

// Rates and accelerations against central differences of the converted pose along a smooth
// user motion: the truncation error is h^2 / 6 times the third derivative (about 1e-9 here),
// so 1e-6 is a bound a wrong term (a missing lever or Edot) cannot meet.
TEST(Frames, RatesAndAccelerationsAreThePosesDerivatives) {
  const UserFrames f(lab_frames());
  const auto user = [](double t) {
    PoseMotion m;
    const Vec6 a = make_pose(0.02, -0.015, 0.01, 0.1, 0.08, 0.3), w = make_pose(1.1, 0.7, 1.9, 1.3, 0.9, 0.6);
    const Vec6 c = make_pose(0.0, 0.0, 0.3, 0.0, 0.0, 0.0);
    for (int i = 0; i < 6; ++i) {
      m.q(i) = c(i) + a(i) * std::sin(w(i) * t);
      m.qdot(i) = a(i) * w(i) * std::cos(w(i) * t);
      m.qddot(i) = -a(i) * w(i) * w(i) * std::sin(w(i) * t);
    }
    return m;
  };
  const double h = 1e-4;
  for (double t = 0.0; t < 3.0; t += 0.37) {
    const PoseMotion now = f.to_platform(user(t));
    const PoseMotion before = f.to_platform(user(t - h)), after = f.to_platform(user(t + h));
    const Vec6 rate = (after.q - before.q) / (2 * h);
    const Vec6 accel = (after.q - 2 * now.q + before.q) / (h * h);
    EXPECT_LT((now.qdot - rate).cwiseAbs().maxCoeff(), 1e-6) << t;
    EXPECT_LT((now.qddot - accel).cwiseAbs().maxCoeff(), 1e-4) << t;  // the second difference is noisier: eps / h^2
    EXPECT_LT((now.q - f.to_platform(user(t).q)).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(Frames, RatesDoNotExistAtPitchNinetyDegrees) {
  FrameParams p;
  p.work_rad[1] = kPi / 2;
  const UserFrames f(p);
  const PoseMotion m =
      f.to_platform(PoseMotion{make_pose(0, 0, 0.3, 0, 0, 0), make_pose(0, 0, 0, 0.1, 0, 0), Vec6::Zero()});
  EXPECT_TRUE(m.q.allFinite());
  EXPECT_FALSE(m.qdot.allFinite());  // the checks refuse it as not finite
}

TEST(Frames, RelativeMovesInTheWorkAndTheToolFrame) {
  const Vec6 u = make_pose(0.01, 0.02, 0.3, 0.0, 0.0, kPi / 2);  // the tool turned a quarter about z
  const Vec6 step = make_pose(0.01, 0.0, 0.0, 0.0, 0.0, 0.0);
  // Along the work frame's x, or along the tool's x, which is the work frame's y now.
  EXPECT_LT((relative_move(u, step, MoveFrame::work) - make_pose(0.02, 0.02, 0.3, 0, 0, kPi / 2)).norm(), 1e-12);
  EXPECT_LT((relative_move(u, step, MoveFrame::tool) - make_pose(0.01, 0.03, 0.3, 0, 0, kPi / 2)).norm(), 1e-12);
  // A roll about the work frame's x is a pitch of the turned tool (about its own -y); about
  // the tool's x it is the tool's roll.
  const Vec6 roll = make_pose(0, 0, 0, 0.1, 0, 0);
  const Mat3 rw = rotation(relative_move(u, roll, MoveFrame::work).tail<3>());
  const Mat3 rt = rotation(relative_move(u, roll, MoveFrame::tool).tail<3>());
  EXPECT_LT((rw - rotation(Vec3(0.1, 0, 0)) * rotation(u.tail<3>())).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((rt - rotation(u.tail<3>()) * rotation(Vec3(0.1, 0, 0))).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((relative_move(u, roll, MoveFrame::work).head<3>() - u.head<3>()).norm(), 1e-15);
}

}  // namespace
