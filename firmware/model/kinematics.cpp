#include "model/kinematics.hpp"

#include "model/rotation.hpp"

namespace stewart::model {

void inverse_kinematics(const JointGeometry& g, const Vec6& q, Legs& out) {
  const Vec3 t = q.head<3>();
  out.rotation = rotation(q.tail<3>());
  for (int i = 0; i < params::kLegs; ++i) {
    out.arm[i] = out.rotation * g.platform[i];
    const Vec3 l = t + out.arm[i] - g.base[i];
    const double s = l.norm();
    out.length_m(i) = s;
    out.unit[i] = s > 0.0 ? Vec3(l / s) : Vec3::Zero();
    out.jacobian.row(i).head<3>() = out.unit[i].transpose();
    out.jacobian.row(i).tail<3>() = out.arm[i].cross(out.unit[i]).transpose();
  }
}

Mat6 twist_from_pose_rate(const Vec3& r) {
  Mat6 t = Mat6::Identity();
  t.bottomRightCorner<3, 3>() = euler_to_omega_base(r);
  return t;
}

Mat6 leg_pose_jacobian(const Legs& legs, const Vec3& r) {
  Mat6 j = legs.jacobian;
  j.rightCols<3>() = legs.jacobian.rightCols<3>() * euler_to_omega_base(r);
  return j;
}

}  // namespace stewart::model
