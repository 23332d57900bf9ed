// From the slow loop's decision to what the fast loop tracks, per leg:
//   leg targets  IK of the commanded pose at the end of the next period,
//   leg rates    J nu at that pose,
//   duty         feed-forward through the motor model,
//                duty = (R F / k_f + k_e sdot) / (V_supply - V_drop), limited to [-1, 1].
// The kinematic baseline uses the same map with the reference pose and no force.
#pragma once

#include <cstdint>

#include "model/geometry.hpp"
#include "model/types.hpp"
#include "control/reference.hpp"
#include "params/profile.hpp"

namespace stewart::control {

struct LegCommand {
  model::Vec6 target_m;         // leg lengths, limited to the stroke
  model::Vec6 rate_m_s;         // leg rates at the target pose
  model::Vec6 duty_ff;          // in [-1, 1]
  std::uint8_t stroke_limited;  // bit i: target i was outside the stroke and was limited
  std::uint8_t duty_limited;    // bit i: duty i was outside [-1, 1] and was limited
  bool valid;                   // false: non-finite input; everything zero
};

struct ActuatorMap {
  model::JointGeometry geometry;
  params::Actuator actuator;
  double dt_s;
  model::Vec6 lead_limit;       // |q_cmd - q_hat| per axis
  model::Vec6 lead_rate_limit;  // |qdot_cmd - qdot_hat| per axis
  double max_leg_speed_m_s;     // loaded full-duty speed: no-load speed less the bridge drop
  model::Vec6 hold_enter;       // |q - q_ref| per axis, estimate and command, to start a hold
  model::Vec6 hold_enter_rate;  // |qdot_cmd| per axis to start a hold
  model::Vec6 hold_leave;       // |q_hat - q_ref| per axis beyond which a hold ends
};

// The commanded state of FL-LQR: the virtual input v integrated as the double integrator
// the linearised platform is. The legs are told where this state will be, not where the
// estimate would drift to: a lead-screw leg is a velocity source, and commanding the
// estimated velocity back to it would be a unity positive feedback through the
// estimator's lag (marginally stable, and unstable with any delay). The feedback stays on
// the estimate through v = -K (xi_hat - xi_des); the state is bounded to within
// lead_limit of the estimate so a stalled platform cannot wind it up.
struct CommandState {
  model::Vec6 q = model::Vec6::Zero();
  model::Vec6 qdot = model::Vec6::Zero();
  bool holding = false;  // the command is the reference's pose at rest (update_hold)
};

// Starts the commanded state at the estimate (on arming and after every fault).
void reset_command(CommandState& s, const model::Vec12& xi_hat);

ActuatorMap make_actuator_map(const params::Profile& p);

// Legs for pose q with Euler rates qdot and leg forces F.
LegCommand legs_for_pose(const ActuatorMap& m, const model::Vec6& q, const model::Vec6& qdot,
                         const model::Vec6& force_n);

// Kinematic baseline: the legs follow inverse kinematics of the reference one period ahead
// (no dynamics, no force feed-forward), each leg target moving at most the actuator's
// loaded speed per period from `previous_target` (which it updates), so that a step in the
// reference becomes a ramp the legs can follow instead of a tracking fault.
LegCommand kinematic_baseline(const ActuatorMap& m, const model::Vec6& q_next, const model::Vec6& qdot_next,
                              model::Vec6& previous_target);

// Whether FL-LQR holds the reference this step (params::Control's hold tolerances): a
// reference at rest with the estimate and the command settled on it starts a hold; the
// reference moving or the estimate leaving the leave band ends it. Holding, the command is
// the reference's pose with zero rate, and legs_for_command is not called: the legs are told
// to be exactly there, at rest, which lets them stop (a leg at rest in its band gets zero
// duty and the self-locking screw holds it, fastloop). Without a hold the estimate's noise,
// through the feedback, keeps every target moving by tens of microns and the legs in motion.
bool update_hold(const ActuatorMap& m, CommandState& s, const model::Vec12& xi_hat, const Reference& ref);

// FL-LQR: advances the commanded state one period under v (q + dt qdot + dt^2 / 2 v, rate
// qdot + dt v), bounds it against the estimate, and maps it. A non-finite input leaves the
// state alone and returns an invalid command.
LegCommand legs_for_command(const ActuatorMap& m, CommandState& s, const model::Vec12& xi_hat,
                            const model::Vec6& accel_cmd, const model::Vec6& force_n);

}  // namespace stewart::control
