#include "control/fl_lqr.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>

#include "control/actuator_map.hpp"
#include "model/rotation.hpp"
#include "support/alloc_guard.hpp"
#include "support/workspace.hpp"

namespace {

using namespace stewart;
using control::ForceCommand;
using control::Reference;
using model::Vec12;
using model::Vec3;
using model::Vec6;

struct Fixture {
  model::DynamicsModel m = model::make_dynamics_model(params::kDefault);
  control::LqrDesign lqr = control::design_lqr(params::kDefault);
  control::FlLqrConfig cfg = control::make_fl_lqr_config(params::kDefault, lqr.K);
};

ForceCommand run(const Fixture& f, const control::FlLqrConfig& cfg, const Vec12& xi, const Reference& ref) {
  model::Legs legs;
  model::inverse_kinematics(f.m.geometry, xi.head<6>(), legs);
  return control::fl_lqr(cfg, f.m, xi, ref, legs);
}

// Applying F to the model gives exactly the commanded Euler-rate acceleration v: the
// feedback linearisation cancels the dynamics (unclamped).
TEST(FlLqr, ForcesLineariseTheModel) {
  Fixture f;
  f.cfg.force_limit_n = 1e9;
  std::mt19937_64 rng(21);
  for (int k = 0; k < 300; ++k) {
    Vec12 xi;
    xi << test::random_pose(rng), test::random_twist(rng, 0.1, 0.5);
    Reference ref{0.0, test::random_pose(rng), test::random_twist(rng, 0.1, 0.5), test::random_twist(rng, 0.5, 2.0)};
    const ForceCommand c = run(f, f.cfg, xi, ref);
    ASSERT_TRUE(c.valid);
    model::Legs legs;
    model::inverse_kinematics(f.m.geometry, xi.head<6>(), legs);
    const Vec3 r = xi.segment<3>(3), rdot = xi.segment<3>(9);
    const model::Mat3 eb = model::euler_to_omega_base(r);
    Vec6 nu;
    nu << xi.segment<3>(6), eb * rdot;
    model::Dynamics d;
    model::compute_dynamics(f.m, nu, legs, d);
    const Vec6 nudot = d.M.ldlt().solve(d.H * c.force_n - d.C_nu - d.G);
    Vec6 qddot;
    qddot << nudot.head<3>(), eb.inverse() * (nudot.tail<3>() - model::euler_to_omega_base_rate(r, rdot) * rdot);
    EXPECT_LT((qddot - c.accel_cmd).cwiseAbs().maxCoeff(), 1e-9);
    // v = qddot_des - K (xi - xi_des) with feed-forward on (default profile).
    const Vec6 expect = ref.qddot - f.lqr.K * control::state_error(xi, ref);
    EXPECT_LT((c.accel_cmd - expect).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(FlLqr, AtRestOnTargetTheForcesCarryTheWeight) {
  Fixture f;
  Vec12 xi = Vec12::Zero();
  xi.head<6>() = model::home_pose(params::kDefault.geometry);
  const Reference ref{0.0, xi.head<6>(), Vec6::Zero(), Vec6::Zero()};
  const ForceCommand c = run(f, f.cfg, xi, ref);
  ASSERT_TRUE(c.valid);
  // By symmetry every leg carries the same share, pushing up (positive).
  EXPECT_GT(c.force_n.minCoeff(), 0.5);
  EXPECT_LT(c.force_n.maxCoeff() - c.force_n.minCoeff(), 1e-9);
  EXPECT_EQ(c.clamped_legs, 0U);
  EXPECT_LT(c.accel_cmd.norm(), 1e-15);
}

TEST(FlLqr, ClampsToTheForceLimitAndReportsWhichLegs) {
  Fixture f;
  Vec12 xi = Vec12::Zero();
  xi.head<6>() = model::home_pose(params::kDefault.geometry);
  Reference ref{0.0, xi.head<6>(), Vec6::Zero(), Vec6::Zero()};
  ref.qddot(2) = 2000.0;  // a 200 g vertical acceleration demand: ~200 N per leg
  const ForceCommand c = run(f, f.cfg, xi, ref);
  ASSERT_TRUE(c.valid);
  EXPECT_EQ(c.clamped_legs, 0x3FU);
  EXPECT_DOUBLE_EQ(c.force_n.maxCoeff(), params::kDefault.control.force_limit_n);
  EXPECT_GT(c.force_request_n.minCoeff(), params::kDefault.control.force_limit_n);
}

TEST(FlLqr, PaperProfileHasNoFeedForward) {
  Fixture f;
  const control::FlLqrConfig paper = control::make_fl_lqr_config(params::kPaper, control::design_lqr(params::kPaper).K);
  EXPECT_FALSE(paper.feedforward);
  Vec12 xi = Vec12::Zero();
  xi.head<6>() = model::home_pose(params::kPaper.geometry);
  Reference ref{0.0, xi.head<6>(), Vec6::Zero(), Vec6::Constant(1.0)};
  EXPECT_LT(run(f, paper, xi, ref).accel_cmd.norm(), 1e-15);
}

TEST(FlLqr, BadInputGivesNoForce) {
  Fixture f;
  Vec12 xi = Vec12::Zero();
  xi.head<6>() = model::home_pose(params::kDefault.geometry);
  Reference ref{0.0, xi.head<6>(), Vec6::Zero(), Vec6::Zero()};
  Vec12 bad = xi;
  bad(7) = NAN;
  ForceCommand c = run(f, f.cfg, bad, ref);
  EXPECT_FALSE(c.valid);
  EXPECT_EQ(c.force_n, Vec6::Zero());
  ref.qddot(1) = INFINITY;
  EXPECT_FALSE(run(f, f.cfg, xi, ref).valid);
}

TEST(FlLqr, SingularPoseIsRefused) {
  Fixture f;
  // The platform flat in the base plane: every leg lies in z = 0 and no leg force can
  // hold the platform up (H loses rank).
  Vec12 xi = Vec12::Zero();
  const Reference ref{0.0, model::home_pose(params::kDefault.geometry), Vec6::Zero(), Vec6::Zero()};
  const ForceCommand c = run(f, f.cfg, xi, ref);
  EXPECT_FALSE(c.valid);
  EXPECT_EQ(c.force_n, Vec6::Zero());
}

TEST(ActuatorMap, DutyFeedForwardFollowsTheMotorModel) {
  const control::ActuatorMap map = control::make_actuator_map(params::kDefault);
  const Vec6 q = model::home_pose(params::kDefault.geometry);
  Vec6 qdot = Vec6::Zero();
  qdot(2) = 0.01;  // rising 1 cm/s
  Vec6 f = Vec6::Constant(10.0);
  const control::LegCommand c = control::legs_for_pose(map, q, qdot, f);
  ASSERT_TRUE(c.valid);
  const params::Actuator& a = params::kDefault.actuator;
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(c.target_m(i), 0.328419963, 1e-9);
    const double duty = (a.resistance_ohm * 10.0 / a.force_constant_n_a + a.back_emf_v_s_m * c.rate_m_s(i)) /
                        (a.supply_v - a.bridge_drop_v);
    EXPECT_NEAR(c.duty_ff(i), duty, 1e-12);
    EXPECT_GT(c.rate_m_s(i), 0.009);  // each leg extends at nearly the platform's speed
  }
  EXPECT_EQ(c.duty_limited, 0U);
  EXPECT_EQ(c.stroke_limited, 0U);
}

TEST(ActuatorMap, LimitsStrokeAndDutyAndReportsThem) {
  const control::ActuatorMap map = control::make_actuator_map(params::kDefault);
  Vec6 q = model::home_pose(params::kDefault.geometry);
  q(2) = 0.6;  // beyond full extension
  const control::LegCommand c = control::legs_for_pose(map, q, Vec6::Zero(), Vec6::Constant(-500.0));
  ASSERT_TRUE(c.valid);
  EXPECT_EQ(c.stroke_limited, 0x3FU);
  EXPECT_EQ(c.duty_limited, 0x3FU);
  EXPECT_EQ(c.target_m, Vec6::Constant(params::kDefault.geometry.leg_max_m));
  EXPECT_EQ(c.duty_ff, Vec6::Constant(-1.0));
  EXPECT_FALSE(control::legs_for_pose(map, Vec6::Constant(NAN), Vec6::Zero(), Vec6::Zero()).valid);
}

TEST(ActuatorMap, CommandStateIntegratesOnePeriodAhead) {
  const control::ActuatorMap map = control::make_actuator_map(params::kDefault);
  Vec12 xi = Vec12::Zero();
  xi.head<6>() = model::home_pose(params::kDefault.geometry);
  xi(8) = 0.02;  // zdot
  Vec6 v = Vec6::Zero();
  v(2) = 1.0;
  control::CommandState s;
  control::reset_command(s, xi);
  const control::LegCommand c = control::legs_for_command(map, s, xi, v, Vec6::Zero());
  Vec6 q_next = xi.head<6>();
  q_next(2) += 0.01 * 0.02 + 0.5 * 0.01 * 0.01 * 1.0;
  Vec6 qdot_next = Vec6::Zero();
  qdot_next(2) = 0.02 + 0.01;
  const control::LegCommand d = control::legs_for_pose(map, q_next, qdot_next, Vec6::Zero());
  EXPECT_LT((c.target_m - d.target_m).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((c.rate_m_s - d.rate_m_s).cwiseAbs().maxCoeff(), 1e-15);
  // The next period integrates from the commanded state, not from the estimate.
  const control::LegCommand e = control::legs_for_command(map, s, xi, v, Vec6::Zero());
  EXPECT_NEAR(s.qdot(2), 0.02 + 0.02, 1e-15);
  EXPECT_NEAR(s.q(2), q_next(2) + 0.01 * 0.03 + 0.5 * 0.01 * 0.01, 1e-15);
  EXPECT_TRUE(e.valid);
}

TEST(ActuatorMap, CommandStateIsBoundedAroundTheEstimate) {
  const control::ActuatorMap map = control::make_actuator_map(params::kDefault);
  Vec12 xi = Vec12::Zero();
  xi.head<6>() = model::home_pose(params::kDefault.geometry);
  control::CommandState s;
  control::reset_command(s, xi);
  Vec6 v = Vec6::Constant(5.0);  // pushing on every axis while the platform never moves
  for (int k = 0; k < 1000; ++k) control::legs_for_command(map, s, xi, v, Vec6::Zero());
  EXPECT_LE((s.q - xi.head<6>()).cwiseAbs().maxCoeff(), map.lead_limit.maxCoeff() + 1e-15);
  EXPECT_LE(((s.q - xi.head<6>()).cwiseAbs() - map.lead_limit).maxCoeff(), 1e-15);
  EXPECT_LE(((s.qdot - xi.tail<6>()).cwiseAbs() - map.lead_rate_limit).maxCoeff(), 1e-15);
  // A NaN input leaves the state alone.
  const control::CommandState before = s;
  v(1) = NAN;
  EXPECT_FALSE(control::legs_for_command(map, s, xi, v, Vec6::Zero()).valid);
  EXPECT_EQ(s.q, before.q);
  EXPECT_EQ(s.qdot, before.qdot);
}

// The settled hold: starts only with the reference at rest and both the estimate and the
// command inside the enter band (the command slow as well), then pins the command to the
// reference's pose at rest; it ends when the reference moves, jumps, or the estimate leaves
// the leave band. NaN never holds.
TEST(ActuatorMap, HoldStartsSettledAndEndsOnMotionJumpOrDisturbance) {
  const control::ActuatorMap map = control::make_actuator_map(params::kDefault);
  Vec12 xi = Vec12::Zero();
  xi.head<6>() = model::home_pose(params::kDefault.geometry);
  const Reference ref{0.0, xi.head<6>(), Vec6::Zero(), Vec6::Zero()};
  control::CommandState s;
  control::reset_command(s, xi);
  ASSERT_GT(map.hold_leave(0), map.hold_enter(0));
  // Off by more than the enter band in x: no hold, the command is left alone.
  xi(0) += 1.5 * map.hold_enter(0);
  s.q(0) = xi(0);
  EXPECT_FALSE(control::update_hold(map, s, xi, ref));
  EXPECT_EQ(s.q(0), xi(0));
  // Inside it but the command still moving: no hold.
  xi(0) = ref.q(0) + 0.5 * map.hold_enter(0);
  s.q(0) = xi(0);
  s.qdot(0) = 2.0 * map.hold_enter_rate(0);
  EXPECT_FALSE(control::update_hold(map, s, xi, ref));
  // Settled: holds, and the command is the reference at rest.
  s.qdot(0) = 0.5 * map.hold_enter_rate(0);
  EXPECT_TRUE(control::update_hold(map, s, xi, ref));
  EXPECT_EQ(s.q, ref.q);
  EXPECT_TRUE(s.qdot.isZero(0.0));
  const control::LegCommand held = control::legs_for_pose(map, s.q, s.qdot, Vec6::Zero());
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(held.rate_m_s(i), 0.0);  // exactly: the fast loop's hold needs a zero rate
    EXPECT_EQ(held.duty_ff(i), 0.0);
  }
  // The estimate wanders beyond the enter band but inside the leave band: still holding.
  xi(0) = ref.q(0) + 0.5 * (map.hold_enter(0) + map.hold_leave(0));
  EXPECT_TRUE(control::update_hold(map, s, xi, ref));
  // Beyond the leave band (a push): the hold ends.
  xi(0) = ref.q(0) + 1.1 * map.hold_leave(0);
  EXPECT_FALSE(control::update_hold(map, s, xi, ref));
  // Settled again, then the reference jumps a little (at rest on both sides): not the hold
  // it was; the enter test decides again, against the new pose.
  xi(0) = ref.q(0);
  EXPECT_TRUE(control::update_hold(map, s, xi, ref));
  Reference jumped = ref;
  jumped.q(0) += 3.0 * map.hold_enter(0);
  EXPECT_FALSE(control::update_hold(map, s, xi, jumped));
  // A moving reference never holds, nor does a NaN estimate.
  Reference moving = ref;
  moving.qdot(3) = 1e-9;
  EXPECT_TRUE(control::update_hold(map, s, xi, ref));
  EXPECT_FALSE(control::update_hold(map, s, xi, moving));
  xi(4) = NAN;
  EXPECT_FALSE(control::update_hold(map, s, xi, ref));
  EXPECT_FALSE(s.holding);
}

TEST(FlLqr, StepAllocatesNothing) {
  Fixture f;
  const control::ActuatorMap map = control::make_actuator_map(params::kDefault);
  Vec12 xi = Vec12::Zero();
  xi.head<6>() = model::home_pose(params::kDefault.geometry);
  const Reference ref{0.0, xi.head<6>(), Vec6::Zero(), Vec6::Zero()};
  model::Legs legs;
  model::inverse_kinematics(f.m.geometry, xi.head<6>(), legs);
  test::AllocGuard guard;
  const ForceCommand c = control::fl_lqr(f.cfg, f.m, xi, ref, legs);
  control::CommandState cs;
  control::reset_command(cs, xi);
  const control::LegCommand l = control::legs_for_command(map, cs, xi, c.accel_cmd, c.force_n);
  EXPECT_TRUE(c.valid && l.valid);
  EXPECT_EQ(guard.count(), 0U);
}

}  // namespace
