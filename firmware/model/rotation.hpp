// Rotation R(r) = Rz(yaw) Ry(pitch) Rx(roll) ({P} to {B}) and the Euler-rate maps:
//   omega   = E_B(r) rdot   (angular velocity in {B})
//   omega_p = E_P(r) rdot   (in {P}; paper eq. 2), E_P = R^T E_B
// with their partial derivatives, for Jacobians and for omegadot = E_B rddot + Edot_B rdot.
#pragma once

#include <cmath>

#include "model/types.hpp"

namespace stewart::model {

// The sines and cosines of the three angles, for a caller that builds several of the maps
// below at one pose (model/frames.cpp): each from these is the same as from the angles.
struct EulerTrig {
  double cr = 1.0, sr = 0.0, cp = 1.0, sp = 0.0, cy = 1.0, sy = 0.0;  // of zero angles
  EulerTrig() = default;
  explicit EulerTrig(const Vec3& r)
      : cr(std::cos(r.x())), sr(std::sin(r.x())), cp(std::cos(r.y())), sp(std::sin(r.y())), cy(std::cos(r.z())),
        sy(std::sin(r.z())) {}
  // Pitch's and yaw's alone (roll's left at zero's), for the maps in {B}, which do not depend
  // on roll: two trigonometric functions fewer in the slow step.
  static EulerTrig pitch_yaw(const Vec3& r) {
    EulerTrig t;
    t.cp = std::cos(r.y());
    t.sp = std::sin(r.y());
    t.cy = std::cos(r.z());
    t.sy = std::sin(r.z());
    return t;
  }
};

inline Mat3 rotation(const EulerTrig& t) {
  const double cr = t.cr, sr = t.sr, cp = t.cp, sp = t.sp, cy = t.cy, sy = t.sy;
  Mat3 m;
  m << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
      -sp, cp * sr, cp * cr;
  return m;
}

inline Mat3 rotation(const Vec3& r) { return rotation(EulerTrig(r)); }

inline Mat3 euler_to_omega_base(const EulerTrig& t) {  // E_B
  Mat3 m;
  m << t.cy * t.cp, -t.sy, 0.0, t.sy * t.cp, t.cy, 0.0, -t.sp, 0.0, 1.0;
  return m;
}
inline Mat3 euler_to_omega_base(const Vec3& r) { return euler_to_omega_base(EulerTrig::pitch_yaw(r)); }

inline Mat3 euler_to_omega_platform(const Vec3& r) {  // E_P
  const double cr = std::cos(r.x()), sr = std::sin(r.x());
  const double cp = std::cos(r.y()), sp = std::sin(r.y());
  Mat3 m;
  m << 1.0, 0.0, -sp, 0.0, cr, cp * sr, 0.0, -sr, cp * cr;
  return m;
}

// dE_B / d r_k for k = 0 (roll), 1 (pitch), 2 (yaw).
inline Mat3 euler_to_omega_base_partial(const EulerTrig& t, int k) {
  const double cp = t.cp, sp = t.sp, cy = t.cy, sy = t.sy;
  Mat3 m = Mat3::Zero();
  if (k == 1) {
    m(0, 0) = -cy * sp;
    m(1, 0) = -sy * sp;
    m(2, 0) = -cp;
  } else if (k == 2) {
    m(0, 0) = -sy * cp;
    m(0, 1) = -cy;
    m(1, 0) = cy * cp;
    m(1, 1) = -sy;
  }
  return m;
}
inline Mat3 euler_to_omega_base_partial(const Vec3& r, int k) {
  return euler_to_omega_base_partial(EulerTrig::pitch_yaw(r), k);
}

// dE_P / d r_k.
inline Mat3 euler_to_omega_platform_partial(const Vec3& r, int k) {
  const double cr = std::cos(r.x()), sr = std::sin(r.x());
  const double cp = std::cos(r.y()), sp = std::sin(r.y());
  Mat3 m = Mat3::Zero();
  if (k == 0) {
    m(1, 1) = -sr;
    m(1, 2) = cp * cr;
    m(2, 1) = -cr;
    m(2, 2) = -cp * sr;
  } else if (k == 1) {
    m(0, 2) = -cp;
    m(1, 2) = -sp * sr;
    m(2, 2) = -sp * cr;
  }
  return m;
}

// Edot_B = sum_k dE_B/dr_k rdot_k (E_B does not depend on roll).
inline Mat3 euler_to_omega_base_rate(const EulerTrig& t, const Vec3& rdot) {
  return euler_to_omega_base_partial(t, 1) * rdot.y() + euler_to_omega_base_partial(t, 2) * rdot.z();
}
inline Mat3 euler_to_omega_base_rate(const Vec3& r, const Vec3& rdot) {
  return euler_to_omega_base_rate(EulerTrig::pitch_yaw(r), rdot);
}

// Angle wrapped to (-pi, pi], bounded work for any finite input.
inline double wrap_angle(double a) {
  if (!std::isfinite(a)) return a;
  a = std::remainder(a, 2.0 * kPi);  // in [-pi, pi]
  return a <= -kPi ? a + 2.0 * kPi : a;
}

}  // namespace stewart::model
