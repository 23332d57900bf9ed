// The ODE plant against the firmware's analytic dynamics (which validates both: they were
// written independently), and the actuator's force-speed line against docs/hardware.md.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <random>

#include "model/dynamics.hpp"
#include "model/kinematics.hpp"
#include "plant/ode_plant.hpp"
#include "support/workspace.hpp"

namespace stewart::sim {
namespace {

using model::Vec3;
using model::Vec6;

PlantParams exact_params() {
  PlantParams pp = kPlantParams;
  pp.substeps = 1;
  pp.quickstep = false;
  return pp;
}

// Platform acceleration over one tiny step from (q, nu) under leg forces F.
Vec6 ode_acceleration(const Vec6& q, const Vec6& nu, const Vec6& f, const PlantParams& pp = exact_params()) {
  OdePlant plant(params::kDefault, pp, Payload{}, q);
  plant.set_velocity(nu);
  plant.set_leg_forces(f);
  constexpr double kDt = 1e-6;
  const Vec6 nu0 = plant.state().nu;
  plant.step(kDt);
  return (plant.state().nu - nu0) / kDt;
}

Vec6 model_acceleration(const Vec6& q, const Vec6& nu, const Vec6& f) {
  const model::DynamicsModel m = model::make_dynamics_model(params::kDefault);
  model::Legs legs;
  model::inverse_kinematics(m.geometry, q, legs);
  model::Dynamics d;
  model::compute_dynamics(m, nu, legs, d);
  return d.M.partialPivLu().solve(d.H * f - d.C_nu - d.G);
}

TEST(OdePlant, BuiltAtAPoseReportsThatPoseAtRest) {
  std::mt19937_64 rng(11);
  for (int k = 0; k < 20; ++k) {
    const Vec6 q = test::random_pose(rng);
    OdePlant plant(params::kDefault, kPlantParams, Payload{}, q);
    const PlantState s = plant.state();
    EXPECT_LT((s.q - q).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT(s.nu.cwiseAbs().maxCoeff(), 1e-15);
    model::Legs legs;
    model::inverse_kinematics(model::make_geometry(params::kDefault.geometry), q, legs);
    EXPECT_LT((s.legs_m - legs.length_m).cwiseAbs().maxCoeff(), 1e-12);
  }
}

// Both models of the legs (plant_params.hpp): the simulator's one body per leg and the
// reference's two.
class BothLegModels : public ::testing::TestWithParam<bool> {
 protected:
  PlantParams params() const {
    PlantParams pp = exact_params();
    return GetParam() ? reference_plant(pp) : pp;
  }
};
INSTANTIATE_TEST_SUITE_P(OdePlant, BothLegModels, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& i) {
                           return i.param ? "TwoBodyLegs" : "OneBodyLegs";
                         });

TEST_P(BothLegModels, AccelerationsMatchTheAnalyticDynamicsWithinTwoPercent) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> force(-30.0, 30.0);
  double worst = 0.0;
  const model::JointGeometry g = model::make_geometry(params::kDefault.geometry);
  int checked = 0;
  for (int k = 0; checked < 50; ++k) {
    const Vec6 q = test::random_pose(rng);
    // Inside the stroke: at an end stop the plant adds the stop's force (the model has none).
    model::Legs legs;
    model::inverse_kinematics(g, q, legs);
    if (legs.length_m.minCoeff() < g.leg_min_m + 1e-3 || legs.length_m.maxCoeff() > g.leg_max_m - 1e-3) continue;
    ++checked;
    const Vec6 nu = test::random_twist(rng, 0.05, 0.3);
    Vec6 f;
    for (int i = 0; i < 6; ++i) f(i) = force(rng);
    const Vec6 a_model = model_acceleration(q, nu, f);
    const Vec6 a_ode = ode_acceleration(q, nu, f, params());
    const double rel = (a_ode - a_model).norm() / a_model.norm();
    worst = std::fmax(worst, rel);
    EXPECT_LT(rel, 0.02) << k << "\n model " << a_model.transpose() << "\n ode   " << a_ode.transpose();
  }
  RecordProperty("worst_relative_error", std::to_string(worst));
  std::printf("worst relative acceleration difference (%s legs): %.3g\n", GetParam() ? "two-body" : "one-body", worst);
}

TEST(OdePlant, GravityAloneAcceleratesDownwardsAndTheStaticForcesHold) {
  const Vec6 q = model::home_pose(params::kDefault.geometry);
  const Vec6 a = ode_acceleration(q, Vec6::Zero(), Vec6::Zero());
  EXPECT_LT(a(2), -1.0);  // falls
  // The analytic static forces H^-1 G hold it: acceleration near zero.
  const model::DynamicsModel m = model::make_dynamics_model(params::kDefault);
  model::Legs legs;
  model::inverse_kinematics(m.geometry, q, legs);
  model::Dynamics d;
  model::compute_dynamics(m, Vec6::Zero(), legs, d);
  const Vec6 f = d.H.partialPivLu().solve(d.G);
  EXPECT_LT(ode_acceleration(q, Vec6::Zero(), f).norm(), 0.02 * std::fabs(a(2)));
}

// A single leg's speed at a duty, under a load held by the other legs: the plant holds the
// platform at home with all legs driven alike and measures the steady leg rate.
double steady_rate(double duty) {
  OdePlant plant(params::kDefault, kPlantParams, Payload{}, model::home_pose(params::kDefault.geometry));
  plant.set_duties(Vec6::Constant(duty), 0);
  for (int k = 0; k < 200; ++k) plant.step(1e-3);
  return plant.state().leg_rate_m_s.mean();
}

TEST(OdeActuator, SpeedFollowsTheDatasheetLineAndTheScrewHolds) {
  // Full duty out: 46 mm/s at 12 V less the bridge drop (9.5 V) and the load (about 1.2 N
  // of platform weight per leg, 0.55 mm/s on the 4.6e-4 (m/s)/N slope).
  const double free_m_s = 0.046 * 9.5 / 12.0;
  const double up = steady_rate(1.0);
  EXPECT_NEAR(up, free_m_s - 4.6e-4 * 1.3, 1.5e-4);
  // Full duty in, the weight pushing the way the legs go: the self-locking screw lets them
  // go no faster than the motor turns it, its free speed (a back-drivable screw would run
  // 0.55 mm/s faster).
  const double down = steady_rate(-1.0);
  EXPECT_NEAR(down, -free_m_s, 1.5e-4);
  // Undriven: the screw holds the platform's weight.
  EXPECT_LT(std::fabs(steady_rate(0.0)), 1e-6);
}

TEST(OdeActuator, UndrivenLegsHoldUpToTheBackDriveForce) {
  // 10 kg on the platform (~19 N per leg) is below the 35 N back-drive force: the screws
  // hold it undriven. 30 kg (~54 N per leg) turns them: the locked rows must let go.
  const auto travel = [](double mass_kg) {
    Payload load;
    load.mass_kg = mass_kg;
    OdePlant plant(params::kDefault, kPlantParams, load, model::home_pose(params::kDefault.geometry));
    plant.set_duties(Vec6::Zero(), 0);
    const Vec6 s0 = plant.state().legs_m;
    for (int k = 0; k < 200; ++k) plant.step(1e-3);
    return (plant.state().legs_m - s0).eval();
  };
  EXPECT_LT(travel(10.0).cwiseAbs().maxCoeff(), 1e-6) << "slipped below the back-drive force";
  EXPECT_LT(travel(30.0).maxCoeff(), -1e-3) << "held although past the back-drive force";
}

TEST(OdeActuator, ReversingCrossesTheBacklashFirst) {
  // Driving out, then in: for the time the motor needs to cross the free play at its free
  // speed the legs do not move (the screw holds them), then they follow.
  OdePlant plant(params::kDefault, kPlantParams, Payload{}, model::home_pose(params::kDefault.geometry));
  plant.set_duties(Vec6::Constant(0.5), 0);
  for (int k = 0; k < 100; ++k) plant.step(1e-3);
  const double s0 = plant.state().legs_m(0);
  plant.set_duties(Vec6::Constant(-0.5), 0);
  const params::Actuator& a = params::kDefault.actuator;
  const double v_nut = 0.5 * (a.supply_v - a.bridge_drop_v) / a.supply_v * a.max_speed_m_s;
  const int dead_ms = static_cast<int>(kPlantParams.backlash_m / v_nut * 1000.0);
  for (int k = 0; k < dead_ms - 2; ++k) plant.step(1e-3);
  EXPECT_NEAR(plant.state().legs_m(0), s0, 1e-6) << "moved inside the backlash (" << dead_ms << " ms)";
  for (int k = 0; k < 100; ++k) plant.step(1e-3);
  EXPECT_LT(plant.state().legs_m(0), s0 - 1e-3);
}

TEST(OdeActuator, BackDrivenLegsAreHeldAtTheBridgeLimit) {
  // 150 kg on the platform needs ~300 N per leg: past the L298N's 2 A (200 N) however the
  // motors are driven, so the legs are back-driven at the limit (the row bounded there).
  Payload heavy;
  heavy.mass_kg = 150.0;
  OdePlant plant(params::kDefault, kPlantParams, heavy, model::home_pose(params::kDefault.geometry));
  const double s0 = plant.state().legs_m(0);
  plant.set_duties(Vec6::Constant(0.3), 0);
  double worst_n = 0.0;
  for (int k = 0; k < 100; ++k) {
    plant.step(1e-3);
    if (k >= 5) worst_n = std::fmax(worst_n, plant.state().drive_force_n.cwiseAbs().maxCoeff());
  }
  const double limit_n = params::kDefault.actuator.force_constant_n_a * kPlantParams.bridge_limit_a;
  EXPECT_GT(plant.state().bridge_limited_steps, 0U);
  EXPECT_LT(worst_n, 1.05 * limit_n);
  EXPECT_LT(plant.state().legs_m(0), s0 - 1e-3) << "the load did not back-drive the legs";

  // The platform alone never gets near it, even at full duty.
  OdePlant light(params::kDefault, kPlantParams, Payload{}, model::home_pose(params::kDefault.geometry));
  light.set_duties(Vec6::Constant(1.0), 0);
  for (int k = 0; k < 100; ++k) light.step(1e-3);
  EXPECT_EQ(light.state().bridge_limited_steps, 0U);
  EXPECT_GT(light.state().drive_force_n.minCoeff(), 0.0) << "a driven leg pushes outwards";
}

TEST(OdeActuator, StalledLegDoesNotMove) {
  OdePlant plant(params::kDefault, kPlantParams, Payload{}, model::home_pose(params::kDefault.geometry));
  const double s0 = plant.state().legs_m(2);
  plant.set_duties(Vec6::Constant(0.8), 1U << 2);
  for (int k = 0; k < 300; ++k) plant.step(1e-3);
  // Leg 2 jammed: it keeps its length to within the joints' compliance while the others
  // push the platform (they cannot move it far without leg 2).
  EXPECT_NEAR(plant.state().legs_m(2), s0, 1e-4);
}

TEST(OdeActuator, EndStopsHoldTheStroke) {
  OdePlant plant(params::kDefault, kPlantParams, Payload{}, model::home_pose(params::kDefault.geometry));
  plant.set_duties(Vec6::Constant(-1.0), 0);
  for (int k = 0; k < 2000; ++k) plant.step(1e-3);
  EXPECT_GT(plant.state().legs_m.minCoeff(), params::kDefault.geometry.leg_min_m - 1e-3);
}

}  // namespace
}  // namespace stewart::sim

namespace stewart::sim {
namespace {

// The same drive on both leg models, and a payload off centre: the legs' lengths agree. The
// one-body leg has the same dynamics (ode_plant.hpp); what differs is how ODE corrects the
// joints' drift (other rows, other error terms) and round-off, and once a leg switches
// between driving and carried a step apart on the two, up to one step of motion at the free
// speed (46 um at full duty). 0.1 mm is four codes of the 10-bit pot over the 100 mm stroke.
TEST(OdePlantLegModels, TheOneBodyLegsFollowTheTwoBodyReference) {
  Payload load;
  load.mass_kg = 1.5;
  load.offset_m = model::Vec3(0.04, -0.02, 0.03);
  const Vec6 home = model::home_pose(params::kDefault.geometry);
  OdePlant fast(params::kDefault, kPlantParams, load, home);
  OdePlant ref(params::kDefault, reference_plant(kPlantParams), load, home);
  double worst_m = 0.0, travel_m = 0.0;
  const Vec6 s0 = ref.state().legs_m;
  for (int k = 0; k < 4000; ++k) {
    Vec6 duty;
    for (int i = 0; i < 6; ++i) duty(i) = 0.7 * std::sin(2.0 * M_PI * (0.4 + 0.13 * i) * k * 1e-3 + i);
    fast.set_duties(duty, 0);
    ref.set_duties(duty, 0);
    fast.step(1e-3);
    ref.step(1e-3);
    worst_m = std::fmax(worst_m, (fast.state().legs_m - ref.state().legs_m).cwiseAbs().maxCoeff());
    travel_m = std::fmax(travel_m, (ref.state().legs_m - s0).cwiseAbs().maxCoeff());
  }
  std::printf("largest leg length difference over 4 s: %.3g m (legs travel up to %.3g m)\n", worst_m, travel_m);
  EXPECT_GT(travel_m, 0.01) << "the drive did not move the legs";
  EXPECT_LT(worst_m, 1e-4);
  const Vec6 dq = fast.state().q - ref.state().q;
  EXPECT_LT(dq.head<3>().cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_LT(dq.tail<3>().cwiseAbs().maxCoeff(), 1e-3);
}

// Held by the screws and still, a step is not given to ODE and changes nothing; once a
// motor turns its screw the plant steps again.
TEST(OdePlantLegModels, StepsAtRestAreSkippedAndChangeNothing) {
  OdePlant plant(params::kDefault, kPlantParams, Payload{}, model::home_pose(params::kDefault.geometry));
  plant.set_duties(Vec6::Zero(), 0);
  for (int k = 0; k < 20; ++k) plant.step(1e-3);
  const PlantState held = plant.state();
  for (int k = 0; k < 500; ++k) plant.step(1e-3);
  const PlantState later = plant.state();
  EXPECT_GE(later.rest_steps, held.rest_steps + 500U);
  EXPECT_EQ(later.q, held.q);
  EXPECT_EQ(later.legs_m, held.legs_m);
  // Driven: the motors cross the backlash (0.15 mm at 17 mm/s, under 10 ms) with the legs
  // still held, then the legs move and every step is solved.
  plant.set_duties(Vec6::Constant(0.5), 0);
  for (int k = 0; k < 100; ++k) plant.step(1e-3);
  const PlantState moving = plant.state();
  EXPECT_LT(moving.rest_steps, later.rest_steps + 15U);
  EXPECT_GT(moving.legs_m.minCoeff() - later.legs_m.maxCoeff(), 1e-3);
  // The reference never skips.
  OdePlant ref(params::kDefault, reference_plant(kPlantParams), Payload{}, model::home_pose(params::kDefault.geometry));
  for (int k = 0; k < 100; ++k) ref.step(1e-3);
  EXPECT_EQ(ref.state().rest_steps, 0U);
}

}  // namespace
}  // namespace stewart::sim
