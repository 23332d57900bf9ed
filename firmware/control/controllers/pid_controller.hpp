// The classical baseline: a PID on the pose error in task space, per axis, with the model's
// gravity as the only force feed-forward (no inertia, no Coriolis terms: that is FL-LQR's
// feedback linearisation, and the difference between the two is what a comparison shows).
//
//   e = xi_hat - xi_ref (angles wrapped), E += e_q dt (each |E| limited: anti-windup)
//   v = qddot_ref - kp e_q - kd e_qdot - ki E          Euler-rate accelerations
//   F = H^-1 G(q_hat), each |F_i| limited to the actuator's force
//
// v drives the same commanded state as FL-LQR's (actuator_map.hpp: a lead-screw leg is a
// velocity source, so the legs are told where the commanded double integrator will be),
// and F is the duty feed-forward that holds the platform's weight. At rest on the reference
// it holds as FL-LQR does (update_hold): no feed-forward, and the integral stands still.
//
// Written against the plug-in interface only (controller.hpp) and the shared blocks
// (kinematics, dynamics, the actuator map), as a researcher would write their own; its
// gains are parameters (params/controllers/pid.hpp).
#pragma once

#include <Eigen/LU>

#include "control/controller.hpp"
#include "control/fl_lqr.hpp"
#include "model/dynamics.hpp"
#include "model/kinematics.hpp"
#include "params/profile.hpp"

namespace stewart::control {

class PidController {
 public:
  explicit PidController(const params::Profile& p) noexcept : force_limit_n_(p.control.force_limit_n) {}
  void follow(const ControlInputs& in) noexcept { restart(in.state); }
  void restart(const model::Vec12& state) noexcept {
    reset_command(command_, state);
    integral_.setZero();
  }
  void step(const ControlInputs& in, ControlOutputs& out) noexcept {
    if (!in.state.allFinite() || !in.reference.q.allFinite() || !in.reference.qdot.allFinite() ||
        !in.reference.qddot.allFinite()) {
      return;
    }
    model::Vec6 force_n;
    if (!gravity_forces(in, force_n)) return;
    if (update_hold(in.actuators, command_, in.state, in.reference)) {
      hold_outputs(in.actuators, command_, out);
      return;
    }
    const auto& g = in.params.pid;
    const model::Vec12 e = state_error(in.state, in.reference);
    model::Vec6 accel = in.reference.qddot;
    for (int a = 0; a < 6; ++a) {
      const bool linear = a < 3;
      const double limit = linear ? g.integral_limit_m_s : g.integral_limit_rad_s;
      const double sum = integral_(a) + e(a) * in.dt_s;
      integral_(a) = sum > limit ? limit : (sum < -limit ? -limit : sum);
      accel(a) -= (linear ? g.kp_translation : g.kp_rotation) * e(a) +
                  (linear ? g.kd_translation : g.kd_rotation) * e(6 + a) +
                  (linear ? g.ki_translation : g.ki_rotation) * integral_(a);
    }
    out.accel_cmd = accel;
    out.force_n = force_n;
    out.legs = legs_for_command(in.actuators, command_, in.state, accel, force_n);
  }

  const model::Vec6& integral() const noexcept { return integral_; }

  // Within the integral's limits the law is linear as it stands; its force is the weight's
  // only, so the model's assumption that the force meets the load leaves out the inertia.
  bool linearised(const ControllerParams& params, LinearLaw& out) const noexcept {
    const auto& g = params.pid;
    out.kind = LinearLaw::Kind::commanded;
    out.feedforward = true;
    for (int a = 0; a < 6; ++a) {
      const bool linear = a < 3;
      out.kp(a) = linear ? g.kp_translation : g.kp_rotation;
      out.kd(a) = linear ? g.kd_translation : g.kd_rotation;
      out.ki(a) = linear ? g.ki_translation : g.ki_rotation;
    }
    return true;
  }

 private:
  // The leg forces that carry the platform's weight at the estimated pose: H F = G. False
  // at a pose where H is (nearly) singular.
  bool gravity_forces(const ControlInputs& in, model::Vec6& force_n) const noexcept {
    model::Legs legs;
    model::inverse_kinematics(in.dynamics.geometry, in.state.head<6>(), legs);
    model::Dynamics d;
    model::compute_dynamics(in.dynamics, model::Vec6::Zero(), legs, d);
    const Eigen::PartialPivLU<model::Mat6> lu(d.H);
    if (!(lu.rcond() >= kSingularRcond)) return false;
    force_n = lu.solve(d.G);
    if (!force_n.allFinite()) return false;
    force_n = force_n.cwiseMax(-force_limit_n_).cwiseMin(force_limit_n_);
    return true;
  }

  double force_limit_n_;
  CommandState command_;
  model::Vec6 integral_ = model::Vec6::Zero();  // of the pose error, m s and rad s
};

}  // namespace stewart::control
