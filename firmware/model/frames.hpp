// The frames a user commands in, as laboratory hexapods offer them (docs/frames.md):
//   work frame {W}   placed in the base frame {B} (position and roll-pitch-yaw)
//   tool frame {T}   placed in the platform frame {P}
//   pivot point c    a point of the platform, in {P}, about which every rotation turns
// A user pose u = [t, r] says: the tool frame's orientation in {W} is R(r), and the pivot
// point sits at t + c_T in {W}, c_T being the pivot in {T}. So t is where the tool's origin is
// when r = 0, a rotation alone leaves the pivot where it is, and with every frame at its
// default (all zero) a user pose is the platform's pose, bit for bit (identity() is then
// true and the conversions copy).
//
// The platform's pose follows as
//   R_P = R_W R(r) R_T^T
//   p_P = p_W + R_W (t + c_T + R(r) d),   c_T = R_T^T (c - p_T),  d = -R_T^T c
// and its rates and accelerations through the angular velocity, which a constant frame only
// rotates (rotation.hpp's E_B maps between Euler rates and omega).
#pragma once

#include "model/types.hpp"

namespace stewart::model {

// The frames' parameters (params/frames in the runtime parameters), metres and radians.
struct FrameParams {
  double work_m[3] = {0.0, 0.0, 0.0};
  double work_rad[3] = {0.0, 0.0, 0.0};  // roll pitch yaw of {W} in {B}
  double tool_m[3] = {0.0, 0.0, 0.0};
  double tool_rad[3] = {0.0, 0.0, 0.0};  // of {T} in {P}
  double pivot_m[3] = {0.0, 0.0, 0.0};   // in {P}
};

// The parameters as 15 values, in the order telemetry carries them: work x y z, roll pitch
// yaw, tool likewise, pivot x y z.
inline constexpr int kFrameValues = 15;
void frame_values(const FrameParams& p, float (&out)[kFrameValues]) noexcept;
FrameParams frame_params(const float (&v)[kFrameValues]) noexcept;

// A pose with its Euler rates and their derivatives, in one frame or the other.
struct PoseMotion {
  Vec6 q;
  Vec6 qdot;
  Vec6 qddot;
};

class UserFrames {
 public:
  UserFrames() noexcept { set(FrameParams{}); }
  explicit UserFrames(const FrameParams& p) noexcept { set(p); }
  // Rebuilds the constant parts (two rotations and three vectors): when the parameters
  // change, never per step.
  void set(const FrameParams& p) noexcept;
  const FrameParams& params() const noexcept { return params_; }
  // Every frame at its default: the conversions copy.
  bool identity() const noexcept { return identity_; }

  // A user pose as the platform's, and back. Angles come back in (-pi, pi], pitch in
  // [-pi/2, pi/2]; at pitch +-pi/2 (never a platform's pose) roll is taken as 0.
  Vec6 to_platform(const Vec6& user) const noexcept;
  Vec6 to_user(const Vec6& platform) const noexcept;
  // With the rates and accelerations. Finite in, finite out, except at pitch +-pi/2 of the
  // platform, where Euler rates do not exist (NaN, which every check refuses).
  PoseMotion to_platform(const PoseMotion& user) const noexcept;

  // The pivot point's position in {B} with the platform at pose q (in {B}).
  Vec3 pivot_in_base(const Vec6& platform) const noexcept;

 private:
  // p_P = p_W + R_W (t + c_T + lever), lever = R(r) d: the platform's origin for a user
  // position t, shared by both conversions.
  Vec3 platform_position(const Vec3& t, const Vec3& lever) const noexcept {
    return work_p_ + work_r_ * (t + pivot_tool_ + lever);
  }

  FrameParams params_;
  bool identity_ = true;
  Mat3 work_r_ = Mat3::Identity();   // R_W
  Vec3 work_p_ = Vec3::Zero();       // p_W
  Mat3 tool_rt_ = Mat3::Identity();  // R_T^T
  Vec3 pivot_tool_ = Vec3::Zero();   // c_T
  Vec3 pivot_lever_ = Vec3::Zero();  // d
  Vec3 pivot_ = Vec3::Zero();        // c
};

// Roll, pitch, yaw of a rotation R = Rz(yaw) Ry(pitch) Rx(roll) (rotation.hpp).
Vec3 euler_of(const Mat3& r) noexcept;

// A relative move (PI's MRW and MRT) from user pose u by delta = [dt, dr]: in the work
// frame, the pivot moves by dt along {W}'s axes and the tool turns by R(dr) about {W}'s axes;
// in the tool frame, along and about the tool's own axes as they are at u. Both turn about
// the pivot.
enum class MoveFrame : unsigned char { work, tool };
Vec6 relative_move(const Vec6& user, const Vec6& delta, MoveFrame frame) noexcept;

}  // namespace stewart::model
