// The sliding-mode controller (control/controllers/smc_controller.hpp): its law inside and
// outside the boundary layer, its force (the model's inverse dynamics), its hold, its
// parameters and its bad inputs.
#include <gtest/gtest.h>

#include <limits>

#include "control/controller_bank.hpp"
#include "control/fl_lqr.hpp"
#include "control_scene.hpp"

namespace stewart::control {
namespace {

// `dz_m` above home and moving up at `vz_m_s`, the reference home at rest.
Scene off_reference(double dz_m, double vz_m_s) {
  Scene s;
  s.state.head<6>() = model::home_pose(s.p.geometry);
  s.state(2) += dz_m;
  s.state(8) = vz_m_s;
  s.reference = Reference{0.0, model::home_pose(s.p.geometry), model::Vec6::Zero(), model::Vec6::Zero()};
  return s;
}

TEST(SmcController, OutsideTheLayerItSwitchesWithItsGain) {
  Scene s = off_reference(0.004, 0.001);  // s = 0.001 + 1.5 * 0.004 = 0.007 m/s > 0.003
  SmcController smc(s.p);
  smc.restart(s.state);
  const Step r = step(smc, s);
  ASSERT_TRUE(r.legs.valid);
  const auto& g = s.params.smc;
  EXPECT_NEAR(r.accel(2), -g.lambda_translation * 0.001 - g.gain_translation, 1e-12);
  EXPECT_NEAR(r.accel(0), 0.0, 1e-12);
  // Twice the error, the same push: a switch, not a gain.
  Scene far = off_reference(0.008, 0.001);
  SmcController smc2(far.p);
  smc2.restart(far.state);
  EXPECT_NEAR(step(smc2, far).accel(2), r.accel(2), 1e-12);
}

TEST(SmcController, InsideTheLayerItIsLinearInTheSurface) {
  Scene s = off_reference(0.001, -0.0005);  // s = -0.0005 + 0.0015 = 0.001 m/s < 0.003
  SmcController smc(s.p);
  smc.restart(s.state);
  const Step r = step(smc, s);
  ASSERT_TRUE(r.legs.valid);
  const auto& g = s.params.smc;
  const double surface = -0.0005 + g.lambda_translation * 0.001;
  EXPECT_NEAR(r.accel(2), g.lambda_translation * 0.0005 - g.gain_translation * surface / g.layer_translation, 1e-12);
}

TEST(SmcController, ItsForceIsTheModelsInverseDynamics) {
  Scene s = off_reference(0.004, 0.001);
  SmcController smc(s.p);
  smc.restart(s.state);
  const Step r = step(smc, s);
  ASSERT_TRUE(r.legs.valid);
  model::Legs legs;
  model::inverse_kinematics(s.dynamics.geometry, s.state.head<6>(), legs);
  const ForceCommand f =
      inverse_dynamics(s.p.control.force_limit_n, kSingularRcond, s.dynamics, s.state, r.accel, legs);
  ASSERT_TRUE(f.valid);
  EXPECT_EQ(r.force, f.force_n);
}

TEST(SmcController, ItsGainsAreItsParameters) {
  Scene s = off_reference(0.004, 0.001);
  s.params.smc.gain_translation = 0.5;
  SmcController smc(s.p);
  smc.restart(s.state);
  EXPECT_NEAR(step(smc, s).accel(2), -s.params.smc.lambda_translation * 0.001 - 0.5, 1e-12);
}

TEST(SmcController, AtRestOnTheReferenceItHolds) {
  Scene s;
  s.reference = Reference{0.0, s.state.head<6>(), model::Vec6::Zero(), model::Vec6::Zero()};
  s.state(2) += 1e-5;
  SmcController smc(s.p);
  smc.restart(s.state);
  Step r;
  for (int k = 0; k < 3; ++k) r = step(smc, s);
  ASSERT_TRUE(r.legs.valid);
  EXPECT_TRUE(r.accel.isZero(0.0));
  EXPECT_TRUE(r.force.isZero(0.0));
  EXPECT_TRUE(r.legs.duty_ff.isZero(0.0));
}

TEST(SmcController, ANonFiniteEstimateOrReferencePostsNothing) {
  for (int which = 0; which < 2; ++which) {
    Scene s = off_reference(0.004, 0.001);
    if (which == 0) s.state(3) = std::numeric_limits<double>::quiet_NaN();
    if (which == 1) s.reference.qdot(2) = std::numeric_limits<double>::infinity();
    SmcController smc(s.p);
    smc.restart(model::Vec12::Zero());
    const Step r = step(smc, s);
    EXPECT_FALSE(r.legs.valid) << which;
    EXPECT_TRUE(r.accel.isApproxToConstant(7.0)) << which;
    EXPECT_TRUE(r.force.isApproxToConstant(7.0)) << which;
  }
}

TEST(SmcController, TheBankRunsItByItsTableName) {
  Scene s = off_reference(0.004, 0.001);
  ControllerId id{};
  ASSERT_TRUE(parse_controller("smc", id));
  ControllerBank bank(s.p);
  bank.restart(s.state);
  SmcController alone(s.p);
  alone.restart(s.state);
  Step a;
  ControlOutputs out{a.legs, a.accel, a.force};
  bank.step(id, s.inputs(0.0), out);
  const Step b = step(alone, s);
  ASSERT_TRUE(a.legs.valid);
  EXPECT_EQ(a.accel, b.accel);
  EXPECT_EQ(a.legs.target_m, b.legs.target_m);
}

}  // namespace
}  // namespace stewart::control
