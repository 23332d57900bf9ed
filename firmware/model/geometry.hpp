// Joint positions of the platform: b_i on the base in {B}, p_i on the platform in {P}.
#pragma once

#include "model/types.hpp"
#include "params/profile.hpp"

namespace stewart::model {

struct JointGeometry {
  Vec3 base[params::kLegs];      // b_i, m
  Vec3 platform[params::kLegs];  // p_i, m
  double leg_min_m;
  double leg_max_m;
};

JointGeometry make_geometry(const params::Geometry& g);

// The home pose [0, 0, home_z, 0, 0, 0].
Vec6 home_pose(const params::Geometry& g);

}  // namespace stewart::model
