// Shared helpers of the model, control and estimation tests: a reproducible sampler of
// the workspace the issue specifies, and the profiles' derived objects.
#pragma once

#include <cstdint>
#include <random>

#include "model/types.hpp"
#include "params/profile.hpp"

namespace stewart::test {

inline model::Vec6 make_pose(double x, double y, double z, double roll, double pitch, double yaw) {
  model::Vec6 q;
  q << x, y, z, roll, pitch, yaw;
  return q;
}

// |x|, |y| <= 0.08 m, z in [0.30, 0.45] m, angles up to 0.25 rad.
inline model::Vec6 random_pose(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> xy(-0.08, 0.08), z(0.30, 0.45), ang(-0.25, 0.25);
  model::Vec6 q;
  q << xy(rng), xy(rng), z(rng), ang(rng), ang(rng), ang(rng);
  return q;
}

inline model::Vec6 random_twist(std::mt19937_64& rng, double v_max, double w_max) {
  std::uniform_real_distribution<double> v(-v_max, v_max), w(-w_max, w_max);
  model::Vec6 nu;
  nu << v(rng), v(rng), v(rng), w(rng), w(rng), w(rng);
  return nu;
}

}  // namespace stewart::test
