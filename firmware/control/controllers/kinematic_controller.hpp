// The kinematic baseline (actuator_map.hpp) as a plug-in controller: the legs follow the
// reference's inverse kinematics one period ahead, rate-limited, with no dynamics and no
// force feed-forward.
#pragma once

#include "control/controller.hpp"
#include "params/profile.hpp"

namespace stewart::control {

class KinematicController {
 public:
  explicit KinematicController(const params::Profile&) noexcept {}
  // Not tracking: the last targets are where the legs are, so tracking starts from there.
  void follow(const ControlInputs& in) noexcept { target_m_ = in.legs_m; }
  // A new reference moves on from the targets the legs were given.
  void restart(const model::Vec12&) noexcept {}
  void step(const ControlInputs& in, ControlOutputs& out) noexcept {
    const Reference next = in.preview.ahead(in.dt_s);
    out.legs = kinematic_baseline(in.actuators, next.q, next.qdot, target_m_);
    out.accel_cmd = in.reference.qddot;
    out.force_n.setZero();
  }
  // Its law is its definition; the weight it does not feed forward is what the model leaves
  // out (tools/frf_model.py: it shows as the model's lead over the measured response).
  bool linearised(const ControllerParams&, LinearLaw& out) const noexcept {
    out = LinearLaw{};
    out.kind = LinearLaw::Kind::ahead;
    return true;
  }

 private:
  model::Vec6 target_m_ = model::Vec6::Zero();  // the last leg targets
};

}  // namespace stewart::control
