// From the slow loop's decision to what the fast loop tracks, per leg:
//   leg targets  IK of the pose predicted for the end of the next period,
//   leg rates    J nu at that pose,
//   duty         feed-forward through the motor model,
//                duty = (R F / k_f + k_e sdot) / (V_supply - V_drop), limited to [-1, 1].
// The kinematic baseline uses the same map with the reference pose and no force.
#pragma once

#include <cstdint>

#include "model/geometry.hpp"
#include "model/types.hpp"
#include "params/profile.hpp"

namespace stewart::control {

struct LegCommand {
  model::Vec6 target_m;     // leg lengths, limited to the stroke
  model::Vec6 rate_m_s;     // leg rates at the target pose
  model::Vec6 duty_ff;      // in [-1, 1]
  std::uint8_t stroke_limited;  // bit i: target i was outside the stroke and was limited
  std::uint8_t duty_limited;    // bit i: duty i was outside [-1, 1] and was limited
  bool valid;               // false: non-finite input; everything zero
};

struct ActuatorMap {
  model::JointGeometry geometry;
  params::Actuator actuator;
  double dt_s;
};

ActuatorMap make_actuator_map(const params::Profile& p);

// Legs for pose q with Euler rates qdot and leg forces F.
LegCommand legs_for_pose(const ActuatorMap& m, const model::Vec6& q, const model::Vec6& qdot,
                         const model::Vec6& force_n);

// Kinematic baseline: the legs follow inverse kinematics of the reference one period ahead
// (no dynamics, no force feed-forward).
LegCommand kinematic_baseline(const ActuatorMap& m, const model::Vec6& q_next,
                              const model::Vec6& qdot_next);

// FL-LQR: the pose one period ahead of the estimate under the commanded acceleration v,
// q + dt qdot + dt^2 / 2 v, with rate qdot + dt v.
LegCommand legs_for_estimate(const ActuatorMap& m, const model::Vec12& xi_hat,
                             const model::Vec6& accel_cmd, const model::Vec6& force_n);

}  // namespace stewart::control
