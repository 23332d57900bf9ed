// The controller table (control/controller_table.hpp) and its bank: ids are rows, names
// parse back, and each plug-in controller commands what the functions it wraps command.
#include <gtest/gtest.h>

#include <limits>
#include <set>
#include <string>

#include "control/controller_bank.hpp"
#include "control_scene.hpp"
#include "control/fl_lqr.hpp"
#include "control/lqr.hpp"
#include "model/geometry.hpp"
#include "model/kinematics.hpp"

namespace stewart::control {
namespace {

TEST(ControllerTable, IdsAreRowsAndNamesAreUniqueAndParseBack) {
  ASSERT_GE(kControllerCount, 2U);
  std::set<std::string> names;
  for (std::size_t i = 0; i < kControllerCount; ++i) {
    const ControllerInfo& c = kControllerTable[i];
    EXPECT_EQ(static_cast<std::size_t>(c.id), i);
    EXPECT_TRUE(names.insert(c.name).second) << c.name;
    EXPECT_GT(std::string(c.about).size(), 10U) << c.name;
    ControllerId back{};
    ASSERT_TRUE(parse_controller(c.name, back)) << c.name;
    EXPECT_EQ(back, c.id);
    EXPECT_EQ(controller_info(static_cast<std::uint8_t>(i)), &c);
  }
  ControllerId unchanged = ControllerId::kinematic;
  EXPECT_FALSE(parse_controller("no-such-controller", unchanged));
  EXPECT_FALSE(parse_controller("", unchanged));
  EXPECT_FALSE(parse_controller(nullptr, unchanged));
  EXPECT_EQ(unchanged, ControllerId::kinematic);
  EXPECT_FALSE(is_controller(static_cast<std::uint8_t>(kControllerCount)));
  EXPECT_EQ(controller_info(255), nullptr);
}

TEST(ControllerBank, FlLqrCommandsWhatTheFunctionsItWrapsCommand) {
  Scene s;
  ControllerBank bank(s.p);
  bank.restart(s.state);
  LegCommand legs{};
  model::Vec6 accel = model::Vec6::Constant(9.0), force = model::Vec6::Constant(9.0);
  ControlOutputs out{legs, accel, force};
  bank.step(ControllerId::fl_lqr, s.inputs(0.5), out);
  ASSERT_TRUE(legs.valid);

  // The same by hand: FL-LQR's force, then the commanded state advanced and mapped.
  const FlLqrConfig cfg = make_fl_lqr_config(s.p, design_lqr(s.p).K);
  model::Legs ik;
  model::inverse_kinematics(s.dynamics.geometry, s.state.head<6>(), ik);
  const ForceCommand f = fl_lqr(cfg, s.dynamics, s.state, s.reference, ik);
  ASSERT_TRUE(f.valid);
  CommandState cs;
  reset_command(cs, s.state);
  ASSERT_FALSE(update_hold(s.actuators, cs, s.state, s.reference));
  const LegCommand want = legs_for_command(s.actuators, cs, s.state, f.accel_cmd, f.force_n);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(legs.target_m(i), want.target_m(i)) << i;
    EXPECT_EQ(legs.rate_m_s(i), want.rate_m_s(i)) << i;
    EXPECT_EQ(legs.duty_ff(i), want.duty_ff(i)) << i;
    EXPECT_EQ(force(i), f.force_n(i)) << i;
    EXPECT_EQ(accel(i), f.accel_cmd(i)) << i;
  }
}

TEST(ControllerBank, ANonFiniteEstimatePostsNothingAndKeepsTheLastCommand) {
  Scene s;
  ControllerBank bank(s.p);
  s.state(0) = std::numeric_limits<double>::quiet_NaN();
  LegCommand legs{};
  legs.valid = false;
  model::Vec6 accel = model::Vec6::Constant(1.5), force = model::Vec6::Constant(-2.5);
  ControlOutputs out{legs, accel, force};
  bank.step(ControllerId::fl_lqr, s.inputs(0.5), out);
  EXPECT_FALSE(legs.valid);
  EXPECT_TRUE(accel.isApproxToConstant(1.5));
  EXPECT_TRUE(force.isApproxToConstant(-2.5));
}

TEST(ControllerBank, KinematicStartsFromTheLegsAndLooksOnePeriodAhead) {
  Scene s;
  ControllerBank bank(s.p);
  bank.follow(s.inputs(0.0));  // its last targets are the legs measured
  LegCommand legs{};
  model::Vec6 accel = model::Vec6::Zero(), force = model::Vec6::Constant(3.0);
  ControlOutputs out{legs, accel, force};
  bank.step(ControllerId::kinematic, s.inputs(0.5), out);
  ASSERT_TRUE(legs.valid);
  model::Vec6 previous = s.legs_m;
  ReferenceGenerator g;
  g.start(Scenario::step, model::home_pose(s.p.geometry));
  const Reference next = g.sample(0.5 + s.p.dt_s);
  const LegCommand want = kinematic_baseline(s.actuators, next.q, next.qdot, previous);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(legs.target_m(i), want.target_m(i)) << i;
    EXPECT_EQ(legs.rate_m_s(i), want.rate_m_s(i)) << i;
  }
  EXPECT_TRUE(force.isZero(0.0));
  EXPECT_EQ(accel, s.reference.qddot);
}

}  // namespace
}  // namespace stewart::control
