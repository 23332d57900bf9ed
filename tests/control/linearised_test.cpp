// A controller's linearised law (controller.hpp, for the closed loop's model in
// tools/frf_model.py) is what its step does near the reference: for every controller of the
// table that offers one, a step on a small error gives the acceleration (or, ahead, the leg
// targets) the law says, so the model cannot drift from the code it models.
#include <gtest/gtest.h>

#include <string>

#include "control/controller_bank.hpp"
#include "control_scene.hpp"

namespace stewart::control {
namespace {

// A reference in motion (not at rest: no hold) near home, and an estimate a little off it in
// every axis: inside the SMC's boundary layer (its surface a tenth of the layer), where its
// law is linear.
Scene near_reference() {
  Scene s;
  const model::Vec6 home = model::home_pose(s.p.geometry);
  model::Vec6 qdot, qddot, e, e_rate;
  qdot << 0.002, -0.001, 0.0015, 0.004, -0.003, 0.005;
  qddot << 0.01, 0.02, -0.015, 0.05, -0.04, 0.03;
  e << 1e-4, -8e-5, 6e-5, 2e-4, -1.5e-4, 1e-4;
  e_rate << 1e-4, 5e-5, -7e-5, 2e-4, 1e-4, -2e-4;
  s.reference = Reference{0.0, home, qdot, qddot};
  s.state.head<6>() = home + e;
  s.state.tail<6>() = qdot + e_rate;
  model::Legs l;
  model::inverse_kinematics(s.dynamics.geometry, s.state.head<6>(), l);
  s.legs_m = l.length_m;
  return s;
}

TEST(Linearised, EveryOfferedLawIsTheStepNearTheReference) {
  int modelled = 0;
  for (const ControllerInfo& info : kControllerTable) {
    SCOPED_TRACE(info.name);
    Scene s = near_reference();
    s.generator.start(Scenario::stream, s.reference.q);
    ControllerBank bank(s.p);
    LinearLaw law;
    if (!bank.linearised(info.id, s.params, law)) continue;
    ++modelled;
    const ControlInputs in = s.inputs(0.0);
    bank.follow(in);
    bank.restart(s.state);
    LegCommand legs{};
    model::Vec6 accel = model::Vec6::Constant(7.0), force = model::Vec6::Constant(7.0);
    ControlOutputs out{legs, accel, force};
    bank.step(info.id, in, out);
    ASSERT_TRUE(legs.valid);
    if (law.kind == LinearLaw::Kind::commanded) {
      const model::Vec12 e = state_error(s.state, s.reference);
      for (int a = 0; a < 6; ++a) {
        // The first step's integral is the error times the period.
        const double want = (law.feedforward ? s.reference.qddot(a) : 0.0) - law.kp(a) * e(a) - law.kd(a) * e(6 + a) -
                            law.ki(a) * e(a) * s.p.dt_s;
        EXPECT_NEAR(accel(a), want, 1e-12) << "axis " << a;
      }
      // Not a zero law passing by accident: the feedback moves the command off qddot_ref.
      EXPECT_GT((accel - s.reference.qddot).cwiseAbs().maxCoeff(), 1e-5);
    } else {
      // Ahead: the legs are told the reference one period on (a still stream: where it is).
      const LegCommand want = legs_for_pose(s.actuators, s.reference.q, model::Vec6::Zero(), model::Vec6::Zero());
      for (int i = 0; i < 6; ++i) EXPECT_NEAR(legs.target_m(i), want.target_m(i), 1e-12) << "leg " << i;
    }
  }
  EXPECT_EQ(modelled, static_cast<int>(kControllerCount)) << "every shipped controller offers its law";
}

// FL-LQR's law is the gain its weights give, designed from the parameters (not the boot's):
// a weight set changes it as the redesign in the firmware would.
TEST(Linearised, FlLqrsLawFollowsItsWeights) {
  Scene s = near_reference();
  ControllerBank bank(s.p);
  LinearLaw before, after;
  ASSERT_TRUE(bank.linearised(ControllerId::fl_lqr, s.params, before));
  const LqrDesign boot = design_lqr(s.p);
  for (int a = 0; a < 6; ++a) {
    EXPECT_EQ(before.kp(a), boot.K(a, a));
    EXPECT_EQ(before.kd(a), boot.K(a, a + 6));
  }
  s.params.fl_lqr.q_x *= 100.0;
  ASSERT_TRUE(bank.linearised(ControllerId::fl_lqr, s.params, after));
  EXPECT_GT(after.kp(0), 5.0 * before.kp(0));
  EXPECT_EQ(after.kp(1), before.kp(1));
  // Weights no gain can be designed for: no law.
  s.params.fl_lqr.r_x = -1.0;
  EXPECT_FALSE(bank.linearised(ControllerId::fl_lqr, s.params, after));
}

}  // namespace
}  // namespace stewart::control
