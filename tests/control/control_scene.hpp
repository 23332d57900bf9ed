// A platform 4 mm above home, at rest, and the step scenario's reference: the inputs a
// controller's unit test steps with.
#pragma once

#include "control/actuator_map.hpp"
#include "control/controller.hpp"
#include "control/controller_table.hpp"
#include "control/reference.hpp"
#include "model/dynamics.hpp"
#include "model/geometry.hpp"
#include "model/kinematics.hpp"
#include "params/profile.hpp"

namespace stewart::control {

struct Scene {
  const params::Profile& p = params::kDefault;
  model::DynamicsModel dynamics = model::make_dynamics_model(p);
  ActuatorMap actuators = make_actuator_map(p);
  ReferenceGenerator generator;
  model::Vec12 state = model::Vec12::Zero();
  model::Mat12 covariance = model::Mat12::Identity() * 1e-6;
  model::Vec6 legs_m;
  Reference reference{};
  Scene() {
    state.head<6>() = model::home_pose(p.geometry);
    state(2) += 0.004;  // 4 mm above home, at rest
    model::Legs l;
    model::inverse_kinematics(dynamics.geometry, state.head<6>(), l);
    legs_m = l.length_m;
    generator.start(Scenario::step, model::home_pose(p.geometry));
    reference = generator.sample(0.5);
  }
  ControllerParams params;
  ControlInputs inputs(double t_s) {
    return ControlInputs{state,     covariance, reference, ReferencePreview(generator, t_s), legs_m, dynamics,
                         actuators, p.dt_s,     params};
  }
};

// What one step of a controller wrote. The force and acceleration start at 7 so that a test
// sees whether the step left them.
struct Step {
  LegCommand legs{};
  model::Vec6 accel = model::Vec6::Constant(7.0);
  model::Vec6 force = model::Vec6::Constant(7.0);
};

// One step of `controller` on the scene at time 0.
template <class C>
Step step(C& controller, Scene& s) {
  Step r;
  ControlOutputs out{r.legs, r.accel, r.force};
  controller.step(s.inputs(0.0), out);
  return r;
}

}  // namespace stewart::control
