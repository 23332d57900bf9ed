// The PID controller (control/controllers/pid_controller.hpp): its law, its integral and
// anti-windup, its gravity feed-forward, its hold, its parameters and its bad inputs.
#include <gtest/gtest.h>

#include <limits>

#include "control/controller_bank.hpp"
#include "control/fl_lqr.hpp"
#include "control_scene.hpp"

namespace stewart::control {
namespace {

// The platform 4 mm above home and moving up at 1 mm/s, the reference home at rest: an
// error in z that no hold takes over.
Scene moving_scene() {
  Scene s;
  s.state(8) = 0.001;
  s.reference = Reference{0.0, model::home_pose(s.p.geometry), model::Vec6::Zero(), model::Vec6::Zero()};
  return s;
}

model::Vec6 gravity_forces(const Scene& s) {
  model::Legs legs;
  model::inverse_kinematics(s.dynamics.geometry, s.state.head<6>(), legs);
  model::Dynamics d;
  model::compute_dynamics(s.dynamics, model::Vec6::Zero(), legs, d);
  return d.H.partialPivLu().solve(d.G);
}

TEST(PidController, CommandsThePidLawWithGravityAsItsForce) {
  Scene s = moving_scene();
  PidController pid(s.p);
  pid.restart(s.state);
  const Step r = step(pid, s);
  ASSERT_TRUE(r.legs.valid);
  const auto& g = s.params.pid;
  const model::Vec12 e = state_error(s.state, s.reference);
  for (int a = 0; a < 6; ++a) {
    const bool lin = a < 3;
    const double want = -(lin ? g.kp_translation : g.kp_rotation) * e(a) -
                        (lin ? g.kd_translation : g.kd_rotation) * e(6 + a) -
                        (lin ? g.ki_translation : g.ki_rotation) * e(a) * s.p.dt_s;
    EXPECT_NEAR(r.accel(a), want, 1e-12) << a;
  }
  EXPECT_LT(r.accel(2), 0.0);  // above the reference: down
  // The force is what holds the weight: H F = G, and it is not FL-LQR's (no M a, no C nu).
  const model::Vec6 f = gravity_forces(s);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(r.force(i), f(i), 1e-9 * f.cwiseAbs().maxCoeff()) << i;
  EXPECT_GT(f.minCoeff(), 0.0);  // every leg pushes up

  // The legs are told where the commanded state goes under that acceleration.
  CommandState cs;
  reset_command(cs, s.state);
  const LegCommand want = legs_for_command(s.actuators, cs, s.state, r.accel, f);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(r.legs.target_m(i), want.target_m(i), 1e-12) << i;
}

TEST(PidController, ItsGainsAreItsParameters) {
  Scene s = moving_scene();
  s.params.pid.kp_translation = 0.0;
  s.params.pid.kd_translation = 0.0;
  s.params.pid.ki_translation = 0.0;
  PidController pid(s.p);
  pid.restart(s.state);
  const Step r = step(pid, s);
  ASSERT_TRUE(r.legs.valid);
  EXPECT_EQ(r.accel(2), 0.0);  // no gain, no feedback: the reference's zero acceleration

  Scene stiff = moving_scene();
  stiff.params.pid.kp_translation *= 2.0;
  PidController pid2(stiff.p);
  pid2.restart(stiff.state);
  Scene base = moving_scene();
  PidController pid3(base.p);
  pid3.restart(base.state);
  EXPECT_LT(step(pid2, stiff).accel(2), step(pid3, base).accel(2));
}

TEST(PidController, TheIntegralIsLimitedAndARestartClearsIt) {
  Scene s = moving_scene();
  PidController pid(s.p);
  pid.restart(s.state);
  const double limit = s.params.pid.integral_limit_m_s;
  const double per_step = 0.004 * s.p.dt_s;
  const int to_limit = static_cast<int>(limit / per_step) + 1;
  for (int k = 0; k < to_limit + 50; ++k) step(pid, s);
  EXPECT_EQ(pid.integral()(2), limit);  // it stops at the limit, whatever the time
  EXPECT_EQ(pid.integral()(0), 0.0);    // no error in x, nothing integrated

  s.state(2) -= 0.008;  // 4 mm below: it integrates back down, and stops at -limit
  for (int k = 0; k < 2 * to_limit + 50; ++k) step(pid, s);
  EXPECT_EQ(pid.integral()(2), -limit);
  pid.restart(s.state);
  EXPECT_TRUE(pid.integral().isZero(0.0));
}

TEST(PidController, AtRestOnTheReferenceItHoldsWithoutFeedForwardAndTheIntegralStill) {
  Scene s;
  s.reference = Reference{0.0, s.state.head<6>(), model::Vec6::Zero(), model::Vec6::Zero()};
  s.state(2) += 1e-5;  // 10 um off: inside the hold band
  PidController pid(s.p);
  pid.restart(s.state);
  Step r;
  for (int k = 0; k < 3; ++k) r = step(pid, s);
  ASSERT_TRUE(r.legs.valid);
  EXPECT_TRUE(r.accel.isZero(0.0));
  EXPECT_TRUE(r.force.isZero(0.0));
  EXPECT_TRUE(r.legs.rate_m_s.isZero(0.0));
  EXPECT_TRUE(r.legs.duty_ff.isZero(0.0));
  EXPECT_TRUE(pid.integral().isZero(0.0));
  model::Legs at_ref;
  model::inverse_kinematics(s.dynamics.geometry, s.reference.q, at_ref);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(r.legs.target_m(i), at_ref.length_m(i), 1e-12) << i;
}

TEST(PidController, ANonFiniteEstimateOrReferencePostsNothingAndChangesNothing) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int which = 0; which < 3; ++which) {
    Scene s = moving_scene();
    PidController pid(s.p);
    pid.restart(s.state);
    step(pid, s);
    const model::Vec6 integral = pid.integral();
    if (which == 0) s.state(4) = nan;
    if (which == 1) s.reference.q(1) = nan;
    if (which == 2) s.reference.qddot(5) = std::numeric_limits<double>::infinity();
    const Step r = step(pid, s);
    EXPECT_FALSE(r.legs.valid) << which;
    EXPECT_TRUE(r.accel.isApproxToConstant(7.0)) << which;  // the last values stay
    EXPECT_TRUE(r.force.isApproxToConstant(7.0)) << which;
    EXPECT_EQ(pid.integral(), integral) << which;
  }
}

TEST(PidController, ASingularPosePostsNothing) {
  // Every base and platform joint at the centre: all six legs along one line, H of rank 1.
  params::Profile p = params::kDefault;
  p.geometry.base_radius_m = 0.0;
  p.geometry.platform_radius_m = 0.0;
  Scene s = moving_scene();
  s.dynamics = model::make_dynamics_model(p);
  PidController pid(s.p);
  pid.restart(s.state);
  const Step r = step(pid, s);
  EXPECT_FALSE(r.legs.valid);
  EXPECT_TRUE(r.force.isApproxToConstant(7.0));
}

TEST(PidController, TheBankRunsItByItsTableName) {
  Scene s = moving_scene();
  ControllerId id{};
  ASSERT_TRUE(parse_controller("pid", id));
  ControllerBank bank(s.p);
  bank.restart(s.state);
  PidController alone(s.p);
  alone.restart(s.state);
  Step a;
  ControlOutputs out{a.legs, a.accel, a.force};
  bank.step(id, s.inputs(0.0), out);
  const Step b = step(alone, s);
  ASSERT_TRUE(a.legs.valid);
  EXPECT_EQ(a.accel, b.accel);
  EXPECT_EQ(a.legs.target_m, b.legs.target_m);
  EXPECT_EQ(bank.pid().integral(), alone.integral());
}

}  // namespace
}  // namespace stewart::control
