// FL-LQR (fl_lqr.hpp) as a plug-in controller: feedback linearisation on the dynamics model
// with an LQR on the error, its commanded state advanced and mapped to the legs
// (actuator_map.hpp), and a hold at rest on a still reference.
//
// Header-only: the bank calls it from the slow step's unit (runtime/firmware.cpp), which
// then keeps its code, and make pil its count, close to what they were before the plug-in
// point (measured in the commit that made it).
#pragma once

#include "control/controller.hpp"
#include "control/fl_lqr.hpp"
#include "control/lqr.hpp"
#include "model/kinematics.hpp"
#include "params/controllers/fl_lqr.hpp"
#include "params/profile.hpp"

namespace stewart::control {

class FlLqrController {
 public:
  explicit FlLqrController(const params::Profile& p) noexcept
      : config_(make_fl_lqr_config(p, design_lqr(p).K)), dt_s_(p.dt_s), discrete_(p.control.discrete_lqr) {
    for (int i = 0; i < 12; ++i) designed_.state[i] = p.control.state_weight[i];
    for (int i = 0; i < 6; ++i) designed_.input[i] = p.control.input_weight[i];
  }
  // New parameters: weights other than the gain's start its redesign, which follow() then
  // carries an axis per slow step (control/lqr.hpp); until it is done the gain is the last
  // one and ready() is false. Weights the gain already has cancel a redesign in progress.
  void configure(const ControllerParams& params) noexcept {
    LqrWeights w;
    params::lqr_weights(params.fl_lqr, w.state, w.input);
    if (w == designed_) {
      redesign_.cancel();
      return;
    }
    if (redesign_.busy() && w == redesign_.weights()) return;
    redesign_.start(w, dt_s_, discrete_);
  }
  // The gain is the one its weights ask for: false while it is being designed, and after a
  // design that failed (the last gain kept; other weights start again).
  bool ready() const noexcept { return redesign_.state() != LqrRedesign::State::failed && !redesign_.busy(); }
  // Not tracking: the commanded state is wherever the estimate is.
  void follow(const ControlInputs& in) noexcept {
    reset_command(command_, in.state);
    if (!redesign_.busy()) return;
    if (redesign_.step() == LqrRedesign::State::done) {
      config_.K = redesign_.result().K;
      designed_ = redesign_.weights();
      redesign_.cancel();
    }
  }
  void restart(const model::Vec12& state) noexcept { reset_command(command_, state); }
  void step(const ControlInputs& in, ControlOutputs& out) noexcept {
    model::Legs legs;
    model::inverse_kinematics(in.dynamics.geometry, in.state.head<6>(), legs);
    const ForceCommand f = fl_lqr(config_, in.dynamics, in.state, in.reference, legs);
    if (!f.valid) return;
    out.force_n = f.force_n;
    out.accel_cmd = f.accel_cmd;
    if (update_hold(in.actuators, command_, in.state, in.reference)) {
      hold_outputs(in.actuators, command_, out);
    } else {
      out.legs = legs_for_command(in.actuators, command_, in.state, f.accel_cmd, f.force_n);
    }
  }

  const FlLqrConfig& config() const noexcept { return config_; }
  const LqrRedesign& redesign() const noexcept { return redesign_; }

  // Near the reference, the law is the LQR's PD on the error with the reference's
  // acceleration fed forward, and the force meets the load (feedback linearisation): for
  // the gain these parameters ask for, designed here (the tools' model; not the slow step's).
  bool linearised(const ControllerParams& params, LinearLaw& out) const noexcept {
    LqrWeights w;
    params::lqr_weights(params.fl_lqr, w.state, w.input);
    const LqrDesign d = design_lqr(w.state, w.input, dt_s_, discrete_);
    if (!d.ok()) return false;
    out.kind = LinearLaw::Kind::commanded;
    out.feedforward = config_.feedforward;
    for (int a = 0; a < 6; ++a) {
      out.kp(a) = d.K(a, a);
      out.kd(a) = d.K(a, a + 6);
      out.ki(a) = 0.0;
    }
    return true;
  }

 private:
  FlLqrConfig config_;
  CommandState command_;
  double dt_s_;
  bool discrete_;
  LqrWeights designed_;  // those config_.K was designed for (a redesign's are its own)
  LqrRedesign redesign_;
};

}  // namespace stewart::control
