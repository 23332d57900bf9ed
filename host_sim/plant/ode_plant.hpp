// The platform as an Open Dynamics Engine multibody model, independent of the firmware's
// analytic model (docs/architecture.md 8): 7 bodies, the platform and one per leg, with the
// paper's masses and inertias; at each base joint a prismatic-universal joint (the
// universal joint's two axes across the leg, the slide along it, end stops at the stroke),
// a ball joint at each platform joint, gravity.
//
// A leg's two parts are one body. The bottom part only turns about the base joint, and
// with the leg's own angular velocity (the universal and the slide lock the turn between
// the parts), so its kinetic energy is a function of that velocity alone: its inertia
// about the base joint, added to the top part's about its own CoM, is all of it, and its
// weight acts on the motion as the torque about the base joint that weight_torque()
// applies. The dynamics are the same as with two bodies and a slider between them (the
// analytic model's accelerations agree to 1e-4, tests/host_sim/plant_test.cpp), with 7
// constraint rows per leg instead of 12: ODE's direct solver costs the cube of the rows,
// and one run goes about 3-4 times faster (stewart_sim's rtf; the note of issue 18).
//
// Each slide is driven by its actuator, whose lead screw is self-locking (docs/hardware.md:
// 35 N back-drive force): the load cannot turn the screw, so a leg moves only while its
// motor turns the screw. The motor first crosses the gear train's backlash at its free
// speed, the leg held still by the screw; then, driving the leg against its load, it
// follows the force-speed line of docs/hardware.md (46 mm/s unloaded, 100 N stalled at 12 V, up
// to the L298N's 2 A): ODE's joint motor on the slider with the slope as CFM, solved
// implicitly, so the stiff electrical damping does not limit the step. Driving the leg
// the way its load pushes, the screw lets it go only at the motor's free speed. The screw
// is a second motor row on the slide, at zero speed or the free speed, up to
// the back-drive force. Which row holds a leg follows from the forces of the step before
// (one 1 ms step late), and each row is left unbounded for ODE's solver (a third faster
// than a bounded row) until it goes past its limit (the bridge's, counted in
// PlantState::bridge_limited_steps, or the back-drive force), bounded there until the load
// eases.
#pragma once

#include <cstdint>

#include "model/geometry.hpp"
#include "model/types.hpp"
#include "params/profile.hpp"
#include "plant/plant_params.hpp"

namespace stewart::sim {

struct Payload {
  double mass_kg = 0.0;
  model::Vec3 offset_m = model::Vec3::Zero();  // in {P}
  // Solid sphere of this radius for its inertia (a lump on the platform).
  double radius_m = 0.03;
};

struct PlantState {
  model::Vec6 q;       // pose: x y z (m), roll pitch yaw (rad), ZYX as the firmware
  model::Vec6 qdot;    // Euler rates
  model::Vec6 nu;      // twist: tdot, omega in {B}
  model::Vec6 legs_m;  // joint to joint
  model::Vec6 leg_rate_m_s;
  model::Vec6 drive_force_n;           // the slider's axial force on each leg in the last step
                                       //   (motor and end stop; positive extends)
  std::uint32_t bridge_limited_steps;  // leg-steps driven at the bridge's current limit
  std::uint64_t rest_steps;            // steps at rest, not given to ODE (PlantParams)
};

class OdePlant {
 public:
  OdePlant(const params::Profile& p, const PlantParams& pp, const Payload& payload, const model::Vec6& pose);
  ~OdePlant();
  OdePlant(const OdePlant&) = delete;
  OdePlant& operator=(const OdePlant&) = delete;

  // Gives every body the velocity twist nu of the platform implies (the legs' consistent
  // with the joints). The pose is the one the plant was built at: its joints were
  // assembled there.
  void set_velocity(const model::Vec6& nu);

  // Per leg, the duty the H-bridge applies (-1..1); the motor model acts from the next
  // step. A stalled leg's motor holds it where it is whatever the duty.
  void set_duties(const model::Vec6& duty, std::uint8_t stalled_mask);
  // Motors and screws off, and these pure forces along the legs instead (positive
  // extends): for checking the analytic dynamics.
  void set_leg_forces(const model::Vec6& force_n);

  // Advances dt_s in substeps.
  void step(double dt_s);

  PlantState state() const;
  double time_s() const { return time_s_; }

 private:
  struct Impl;
  Impl* impl_;
  double time_s_ = 0.0;
};

// Euler angles (roll, pitch, yaw) of R = Rz Ry Rx, pitch in [-pi/2, pi/2].
model::Vec3 euler_from_rotation(const model::Mat3& R);

}  // namespace stewart::sim
