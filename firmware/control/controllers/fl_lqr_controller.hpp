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
#include "params/profile.hpp"

namespace stewart::control {

class FlLqrController {
 public:
  explicit FlLqrController(const params::Profile& p) noexcept : config_(make_fl_lqr_config(p, design_lqr(p).K)) {}
  // Not tracking: the commanded state is wherever the estimate is.
  void follow(const ControlInputs& in) noexcept { reset_command(command_, in.state); }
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

 private:
  FlLqrConfig config_;
  CommandState command_;
};

}  // namespace stewart::control
