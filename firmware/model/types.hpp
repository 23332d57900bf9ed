// Fixed-size Eigen types of the model, and the layout of the state declared once.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace stewart::model {

using Vec3 = Eigen::Matrix<double, 3, 1>;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Vec12 = Eigen::Matrix<double, 12, 1>;
using Mat3 = Eigen::Matrix<double, 3, 3>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat12 = Eigen::Matrix<double, 12, 12>;
using Mat6x12 = Eigen::Matrix<double, 6, 12>;

// Pose q = [x y z roll pitch yaw] (m, rad), R = Rz(yaw) Ry(pitch) Rx(roll) maps {P} to {B}.
// State xi = [q, qdot] with Euler rates. Twist nu = [tdot, omega], omega in {B}.
// pi, for targets whose C library does not define M_PI (newlib in strict mode).
inline constexpr double kPi = 3.14159265358979323846;
// Degrees are for people (the IMU's Euler frames, the operator's poses); the code is in rad.
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;

namespace idx {
inline constexpr int kX = 0, kY = 1, kZ = 2, kRoll = 3, kPitch = 4, kYaw = 5;
inline constexpr int kPose = 0;  // xi.segment<6>(kPose) = q
inline constexpr int kRate = 6;  // xi.segment<6>(kRate) = qdot
}  // namespace idx

inline Mat3 skew(const Vec3& v) {
  Mat3 s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

}  // namespace stewart::model
