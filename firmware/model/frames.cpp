#include "model/frames.hpp"

#include <cmath>

#include "model/rotation.hpp"

namespace stewart::model {
namespace {

Vec3 vec3(const double (&v)[3]) { return Vec3(v[0], v[1], v[2]); }

bool all_zero(const double (&v)[3]) { return v[0] == 0.0 && v[1] == 0.0 && v[2] == 0.0; }

// Euler rates from the angular velocity in {B}: E_B(r)^-1 omega, written out (E_B is lower
// block-triangular but for one entry). NaN within 1e-9 of cos(pitch) = 0, where no rates
// exist (cos(pi/2) itself is 6e-17 in doubles, not 0): a platform never tilts so far.
Vec3 euler_rates(const EulerTrig& t, const Vec3& omega) {
  const double roll_rate = std::fabs(t.cp) < 1e-9 ? NAN : (t.cy * omega.x() + t.sy * omega.y()) / t.cp;
  return Vec3(roll_rate, -t.sy * omega.x() + t.cy * omega.y(), omega.z() + t.sp * roll_rate);
}

// The sines and cosines of a rotation's angles read off the matrix itself (R20 = -sin(pitch),
// R21 = cos(pitch) sin(roll), ...): no trigonometry in the slow step for the platform's angles.
EulerTrig trig_of(const Mat3& r) {
  EulerTrig t;
  t.sp = -r(2, 0);
  t.cp = std::sqrt(r(2, 1) * r(2, 1) + r(2, 2) * r(2, 2));
  if (t.cp < 1e-12) {  // pitch +-90 deg: euler_of's roll 0, its yaw from the first two rows
    t.cr = 1.0;
    t.sr = 0.0;
    const double n = std::sqrt(r(0, 1) * r(0, 1) + r(1, 1) * r(1, 1));
    t.cy = r(1, 1) / n;
    t.sy = -r(0, 1) / n;
    return t;
  }
  t.cr = r(2, 2) / t.cp;
  t.sr = r(2, 1) / t.cp;
  t.cy = r(0, 0) / t.cp;
  t.sy = r(1, 0) / t.cp;
  return t;
}

}  // namespace

Vec3 euler_of(const Mat3& r) noexcept {
  const double s = -r(2, 0);
  const double pitch = std::asin(s > 1.0 ? 1.0 : (s < -1.0 ? -1.0 : s));
  // Within a few ulps of +-90 degrees roll and yaw share one axis: all of it is yaw.
  if (std::fabs(s) > 1.0 - 1e-12) return Vec3(0.0, pitch, std::atan2(-r(0, 1), r(1, 1)));
  return Vec3(std::atan2(r(2, 1), r(2, 2)), pitch, std::atan2(r(1, 0), r(0, 0)));
}

void frame_values(const FrameParams& p, float (&out)[kFrameValues]) noexcept {
  const double* const parts[5] = {p.work_m, p.work_rad, p.tool_m, p.tool_rad, p.pivot_m};
  for (int k = 0; k < kFrameValues; ++k) out[k] = static_cast<float>(parts[k / 3][k % 3]);
}

FrameParams frame_params(const float (&v)[kFrameValues]) noexcept {
  FrameParams p;
  double* const parts[5] = {p.work_m, p.work_rad, p.tool_m, p.tool_rad, p.pivot_m};
  for (int k = 0; k < kFrameValues; ++k) parts[k / 3][k % 3] = v[k];
  return p;
}

void UserFrames::set(const FrameParams& p) noexcept {
  params_ = p;
  identity_ =
      all_zero(p.work_m) && all_zero(p.work_rad) && all_zero(p.tool_m) && all_zero(p.tool_rad) && all_zero(p.pivot_m);
  work_r_ = rotation(vec3(p.work_rad));
  work_p_ = vec3(p.work_m);
  tool_rt_ = rotation(vec3(p.tool_rad)).transpose();
  pivot_ = vec3(p.pivot_m);
  pivot_tool_ = tool_rt_ * (pivot_ - vec3(p.tool_m));
  pivot_lever_ = -(tool_rt_ * pivot_);
}

Vec6 UserFrames::to_platform(const Vec6& user) const noexcept {
  if (identity_) return user;
  const Mat3 ru = rotation(user.tail<3>());
  Vec6 q;
  q.head<3>() = platform_position(user.head<3>(), ru * pivot_lever_);
  q.tail<3>() = euler_of(work_r_ * ru * tool_rt_);
  return q;
}

Vec6 UserFrames::to_user(const Vec6& platform) const noexcept {
  if (identity_) return platform;
  const Mat3 ru = work_r_.transpose() * rotation(platform.tail<3>()) * tool_rt_.transpose();
  Vec6 u;
  u.head<3>() = work_r_.transpose() * (platform.head<3>() - work_p_) - pivot_tool_ - ru * pivot_lever_;
  u.tail<3>() = euler_of(ru);
  return u;
}

PoseMotion UserFrames::to_platform(const PoseMotion& user) const noexcept {
  if (identity_) return user;
  // Each trigonometric function once: this runs in every slow step (make pil).
  const Vec3 ru_rates = user.qdot.tail<3>();
  const EulerTrig tu(user.q.tail<3>());
  const Mat3 ru = rotation(tu);
  // The angular velocity and acceleration in {W}: omega = E_B rdot, alpha = E_B rddot + Edot_B rdot.
  const Mat3 e = euler_to_omega_base(tu);
  const Vec3 omega_w = e * ru_rates;
  const Vec3 alpha_w = e * user.qddot.tail<3>() + euler_to_omega_base_rate(tu, ru_rates) * ru_rates;
  const Vec3 lever = ru * pivot_lever_;  // from the pivot to the platform's origin, in {W}
  const Vec3 omega_x_lever = omega_w.cross(lever);

  PoseMotion out;
  out.q.head<3>() = platform_position(user.q.head<3>(), lever);
  out.qdot.head<3>() = work_r_ * (user.qdot.head<3>() + omega_x_lever);
  out.qddot.head<3>() = work_r_ * (user.qddot.head<3>() + alpha_w.cross(lever) + omega_w.cross(omega_x_lever));

  const Mat3 rp = work_r_ * ru * tool_rt_;
  const EulerTrig tp = trig_of(rp);
  const Vec3 rp_rates = euler_rates(tp, work_r_ * omega_w);
  // alpha = E_B(rp) rpddot + Edot_B(rp, rpdot) rpdot, solved for rpddot.
  out.q.tail<3>() = euler_of(rp);
  out.qdot.tail<3>() = rp_rates;
  out.qddot.tail<3>() = euler_rates(tp, work_r_ * alpha_w - euler_to_omega_base_rate(tp, rp_rates) * rp_rates);
  return out;
}

Vec3 UserFrames::pivot_in_base(const Vec6& platform) const noexcept {
  return platform.head<3>() + rotation(platform.tail<3>()) * pivot_;
}

Vec6 relative_move(const Vec6& user, const Vec6& delta, MoveFrame frame) noexcept {
  const Mat3 ru = rotation(user.tail<3>());
  const Mat3 rd = rotation(delta.tail<3>());
  Vec6 out;
  if (frame == MoveFrame::work) {
    out.head<3>() = user.head<3>() + delta.head<3>();
    out.tail<3>() = euler_of(rd * ru);
  } else {
    out.head<3>() = user.head<3>() + ru * delta.head<3>();
    out.tail<3>() = euler_of(ru * rd);
  }
  return out;
}

}  // namespace stewart::model
