// A sliding-mode controller on the model's inverse dynamics, one of the robust family the
// paper names: per axis, the sliding surface s = e_rate + lambda e (e = xi_hat - xi_ref,
// angles wrapped), and the virtual input
//
//   v = qddot_ref - lambda e_rate - k sat(s / phi)        Euler-rate accelerations
//   F = H^-1 (M a + C nu + G)                             (inverse_dynamics, as FL-LQR)
//
// sat is the boundary layer (linear within |s| < phi) that keeps the switch from chattering
// at the 100 Hz step. The model's inverse dynamics cancel what it knows; the switch pushes
// with k against what it does not (a payload, friction), which drives s to the layer in a
// bounded time whatever the error's cause, as long as the unknown acceleration is below k.
// Like every controller here, v drives the commanded state the legs are told
// (actuator_map.hpp), and at rest on the reference it holds (update_hold).
//
// Written against the plug-in interface only (controller.hpp) and the shared blocks; its
// gains are parameters (params/controllers/smc.hpp).
#pragma once

#include "control/controller.hpp"
#include "control/fl_lqr.hpp"
#include "model/kinematics.hpp"
#include "params/profile.hpp"

namespace stewart::control {

class SmcController {
 public:
  explicit SmcController(const params::Profile& p) noexcept : force_limit_n_(p.control.force_limit_n) {}
  void follow(const ControlInputs& in) noexcept { reset_command(command_, in.state); }
  void restart(const model::Vec12& state) noexcept { reset_command(command_, state); }
  void step(const ControlInputs& in, ControlOutputs& out) noexcept {
    if (!in.state.allFinite() || !in.reference.q.allFinite() || !in.reference.qdot.allFinite() ||
        !in.reference.qddot.allFinite()) {
      return;
    }
    const auto& g = in.params.smc;
    const model::Vec12 e = state_error(in.state, in.reference);
    model::Vec6 v = in.reference.qddot;
    for (int a = 0; a < 6; ++a) {
      const bool linear = a < 3;
      const double lambda = linear ? g.lambda_translation : g.lambda_rotation;
      const double k = linear ? g.gain_translation : g.gain_rotation;
      const double phi = linear ? g.layer_translation : g.layer_rotation;
      const double s = e(6 + a) + lambda * e(a);
      const double ratio = s / phi;
      const double switched = ratio > 1.0 ? 1.0 : (ratio < -1.0 ? -1.0 : ratio);
      v(a) -= lambda * e(6 + a) + k * switched;
    }
    model::Legs legs;
    model::inverse_kinematics(in.dynamics.geometry, in.state.head<6>(), legs);
    const ForceCommand f = inverse_dynamics(force_limit_n_, kSingularRcond, in.dynamics, in.state, v, legs);
    if (!f.valid) return;
    if (update_hold(in.actuators, command_, in.state, in.reference)) {
      hold_outputs(in.actuators, command_, out);
      return;
    }
    out.accel_cmd = f.accel_cmd;
    out.force_n = f.force_n;
    out.legs = legs_for_command(in.actuators, command_, in.state, f.accel_cmd, f.force_n);
  }

  // Inside the boundary layer (|s| < phi) the switch is linear and the law a PD:
  // v = qddot_ref - (lambda + k / phi) e_rate - (lambda k / phi) e. Outside it the push is k
  // whatever the error, which no linear model has: the model holds for motions whose
  // surface stays within the layer.
  bool linearised(const ControllerParams& params, LinearLaw& out) const noexcept {
    const auto& g = params.smc;
    out.kind = LinearLaw::Kind::commanded;
    out.feedforward = true;
    for (int a = 0; a < 6; ++a) {
      const bool linear = a < 3;
      const double lambda = linear ? g.lambda_translation : g.lambda_rotation;
      const double per_s =
          (linear ? g.gain_translation : g.gain_rotation) / (linear ? g.layer_translation : g.layer_rotation);
      out.kp(a) = lambda * per_s;
      out.kd(a) = lambda + per_s;
      out.ki(a) = 0.0;
    }
    return true;
  }

 private:
  double force_limit_n_;
  CommandState command_;
};

}  // namespace stewart::control
