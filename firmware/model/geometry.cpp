#include "model/geometry.hpp"

#include <cmath>

namespace stewart::model {

namespace {}

JointGeometry make_geometry(const params::Geometry& g) {
  JointGeometry j{};
  for (int i = 0; i < params::kLegs; ++i) {
    const double ab = g.base_joint_angle_deg[i] * kDegToRad;
    const double ap = g.platform_joint_angle_deg[i] * kDegToRad;
    j.base[i] = Vec3(g.base_radius_m * std::cos(ab), g.base_radius_m * std::sin(ab), 0.0);
    j.platform[i] = Vec3(g.platform_radius_m * std::cos(ap), g.platform_radius_m * std::sin(ap), 0.0);
  }
  j.leg_min_m = g.leg_min_m;
  j.leg_max_m = g.leg_max_m;
  return j;
}

Vec6 home_pose(const params::Geometry& g) {
  Vec6 q = Vec6::Zero();
  q(idx::kZ) = g.home_z_m;
  return q;
}

}  // namespace stewart::model
