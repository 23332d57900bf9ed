// Feedback linearisation + LQR (paper eq. 10-13, in the twist form of docs/architecture.md 5):
//   v = [qddot_des] - K (xi - xi_des)        Euler-rate acceleration (feed-forward optional)
//   a = [v_t; E_B v_r + Edot_B rdot]         the same as a twist acceleration
//   F = H^-1 (M a + C nu + G)                solved, never inverted
// then every |F_i| limited to the actuator's force, with the clamp reported per leg.
#pragma once

#include <cstdint>

#include "control/lqr.hpp"
#include "control/reference.hpp"
#include "model/dynamics.hpp"
#include "model/kinematics.hpp"
#include "model/types.hpp"

namespace stewart::control {

struct ForceCommand {
  model::Vec6 force_n;          // what to apply, limited
  model::Vec6 force_request_n;  // before the limit
  model::Vec6 accel_cmd;        // v, the virtual input (Euler-rate accelerations)
  std::uint8_t clamped_legs;    // bit i set: leg i's force was limited
  bool valid;                   // false: non-finite input or H (nearly) singular; F = 0
};

// H = J^T loses rank only near a singular pose; well inside the workspace its reciprocal
// condition number is ~0.1, so below 1e-6 a pose is treated as singular: true
// singularities, without false alarms.
inline constexpr double kSingularRcond = 1e-6;

struct FlLqrConfig {
  Gain K;
  bool feedforward;
  double force_limit_n;
  // Below this reciprocal condition number of H the pose is treated as singular.
  double min_rcond;
};

FlLqrConfig make_fl_lqr_config(const params::Profile& p, const Gain& K);

// xi - xi_des with the angle components wrapped to (-pi, pi].
model::Vec12 state_error(const model::Vec12& xi, const Reference& ref);

// The leg forces that give the platform the Euler-rate acceleration v at the estimate:
// F = H^-1 (M a + C nu + G), each limited to force_limit_n (the feedback linearisation,
// shared by every controller that uses the model's inverse dynamics). Invalid, F = 0, at
// a pose where H's reciprocal condition number is below min_rcond or on a non-finite
// result. `legs` must be inverse_kinematics(xi_hat's pose); xi_hat and v must be finite.
ForceCommand inverse_dynamics(double force_limit_n, double min_rcond, const model::DynamicsModel& m,
                              const model::Vec12& xi_hat, const model::Vec6& v, const model::Legs& legs);

// `legs` must be inverse_kinematics(xi_hat's pose).
ForceCommand fl_lqr(const FlLqrConfig& c, const model::DynamicsModel& m, const model::Vec12& xi_hat,
                    const Reference& ref, const model::Legs& legs);

}  // namespace stewart::control
