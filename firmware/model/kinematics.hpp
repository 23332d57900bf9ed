// Inverse kinematics and the leg Jacobian.
//   l_i = t + R p_i - b_i,  s_i = |l_i|,  n_i = l_i / s_i
//   sdot = J nu, row i of J = [n_i^T, ((R p_i) x n_i)^T], nu = [tdot; omega] (omega in {B})
//   ds/dq = J T(r), T = blkdiag(I, E_B(r)), for pose rates q̇ with Euler rates.
#pragma once

#include "model/geometry.hpp"
#include "model/types.hpp"

namespace stewart::model {

struct Legs {
  Mat3 rotation;             // R(r)
  Vec3 arm[params::kLegs];   // R p_i, the platform joint relative to t, in {B}
  Vec3 unit[params::kLegs];  // n_i
  Vec6 length_m;             // s_i
  Mat6 jacobian;             // J (sdot = J nu)
};

// Fills `out` for pose q. A degenerate leg (s_i = 0) gets n_i = 0; callers that need n_i
// check lengths against the geometry's limits first.
void inverse_kinematics(const JointGeometry& g, const Vec6& q, Legs& out);

// T(r) = blkdiag(I, E_B(r)): nu = T(r) qdot.
Mat6 twist_from_pose_rate(const Vec3& r);

// ds/dq = J T(r), the leg Jacobian with respect to the pose (Euler angles).
Mat6 leg_pose_jacobian(const Legs& legs, const Vec3& r);

}  // namespace stewart::model
