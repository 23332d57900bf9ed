// The controller plug-in point: what the slow step gives a controller and what it returns.
// Every controller of the table (controller_table.hpp) is a class with
//
//   explicit C(const params::Profile& p) noexcept;          its design, from the profile
//   void follow(const ControlInputs& in) noexcept;           every step while not tracking
//   void restart(const model::Vec12& state) noexcept;        a new reference starts
//   void step(const ControlInputs& in, ControlOutputs& out) noexcept;   tracking (RUN)
//
// and, if it prepares something from its parameters (FL-LQR designing its gain), may offer
//
//   void configure(const ControllerParams& p) noexcept;      as parameters are set or loaded
//   bool ready() const noexcept;                              false: the firmware will not arm on it
//
// and, for the closed loop's model (stewart_model loop, tools/frf.py --model: its frequency
// response drawn beside the measured one), its law near the reference (LinearLaw below):
//
//   bool linearised(const ControllerParams& p, LinearLaw& out) const noexcept;
//
// No heap, no exceptions, every loop bounded. The Firmware holds one instance of each, and
// a controller's state lives in its instance: a second Firmware in the same process (the
// soak's threads) has controllers of its own. The firmware checks what comes out (a leg
// command that is not valid posts nothing: the fast loop holds its last target, and its
// stale-setpoint watchdog faults if that persists), and the fast loop limits every leg.
#pragma once

#include <cstdint>

#include "control/actuator_map.hpp"
#include "control/controller_table.hpp"
#include "control/reference.hpp"
#include "model/dynamics.hpp"
#include "model/types.hpp"

namespace stewart::control {

// The reference at later times than this step's, for a controller that looks ahead (the
// kinematic baseline commands where the reference will be one period on).
class ReferencePreview {
 public:
  // `frames`: the user's frames the generator's references are in (nullptr: the platform's).
  ReferencePreview(ReferenceGenerator& generator, double t_s, const model::UserFrames* frames = nullptr) noexcept
      : generator_(generator), t_s_(t_s), frames_(frames) {}
  Reference ahead(double dt_s) const noexcept {
    const Reference r = generator_.sample(t_s_ + dt_s);
    return frames_ == nullptr ? r : to_platform(*frames_, r);
  }

 private:
  ReferenceGenerator& generator_;
  double t_s_;
  const model::UserFrames* frames_;
};

// A controller's law near a reference it tracks, per axis, as the closed loop's model takes
// it (tools/frf_model.py), with e = estimate - reference (angles wrapped):
//   commanded  the commanded state that legs_for_command advances, driven by
//              accel = (feedforward ? qddot_ref : 0) - kp e - kd e_rate - ki integral(e dt),
//              with a force that meets the load (what the model assumes of it)
//   ahead      the legs told the reference one period ahead, with its rate
struct LinearLaw {
  enum class Kind : std::uint8_t { commanded, ahead };
  Kind kind = Kind::ahead;
  bool feedforward = false;
  model::Vec6 kp = model::Vec6::Zero();  // 1/s^2
  model::Vec6 kd = model::Vec6::Zero();  // 1/s
  model::Vec6 ki = model::Vec6::Zero();  // 1/s^3
};

struct ControlInputs {
  const model::Vec12& state;       // the estimate [q; qdot]: pose (m, rad) and Euler rates
  const model::Mat12& covariance;  // the estimate's covariance
  const Reference& reference;      // at this step's time, with rates and accelerations
  ReferencePreview preview;        // the reference later on
  const model::Vec6& legs_m;       // the legs measured in this step, joint to joint
  const model::DynamicsModel& dynamics;
  const ActuatorMap& actuators;  // geometry, stroke, speeds: pose to leg command
  double dt_s;                   // the slow step's period
  // Every controller's parameters (controller_table.hpp), as the parameter table holds them
  // now: a controller reads its own, params.<its member>.
  const ControllerParams& params;
};

// Where a controller writes its command: references into the slow step's own storage, so
// that nothing is copied on the way to the fast loop.
struct ControlOutputs {
  // For the fast loop: leg targets, rates and duty feed-forward. Invalid on entry; a
  // controller that leaves it so posts nothing this step.
  LegCommand& legs;
  // For the estimator's prediction and for telemetry: the commanded Euler-rate acceleration
  // and the leg forces. They hold the last step's values on entry: a controller that
  // computes none this step leaves them.
  model::Vec6& accel_cmd;
  model::Vec6& force_n;
};

// A hold (update_hold said so this step): the legs are told to be at the commanded pose, at
// rest, with no rate and no force feed-forward, so that they may stop and their
// self-locking screws carry the weight. Every controller that holds holds so.
inline void hold_outputs(const ActuatorMap& m, const CommandState& s, ControlOutputs& out) noexcept {
  out.accel_cmd.setZero();
  out.force_n.setZero();
  out.legs = legs_for_pose(m, s.q, s.qdot, model::Vec6::Zero());
}

}  // namespace stewart::control
