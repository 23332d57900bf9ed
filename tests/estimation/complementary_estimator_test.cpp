// The complementary estimator on synthetic legs and IMU: its init, its steady-state noise
// against the covariance it reports, a ramp followed without lag, the gyro's bias learnt,
// every bad input refused without a change, and the faults it owns.
#include "estimation/estimators/complementary_estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "model/geometry.hpp"
#include "model/kinematics.hpp"
#include "model/rotation.hpp"
#include "params/param_table.hpp"
#include "params/profile.hpp"
#include "support/alloc_guard.hpp"
#include "support/workspace.hpp"

namespace {

using namespace stewart;
using estimation::ComplementaryEstimator;
using estimation::EstimatorInit;
using estimation::EstimatorSetup;
using estimation::Measurements;
using model::Vec3;
using model::Vec6;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Scene {
  const params::Profile& profile = params::kDefault;
  params::RuntimeParams values = params::default_runtime_params(params::kDefault);
  double leg_delay_s = 0.0;
  model::JointGeometry geometry = model::make_geometry(params::kDefault.geometry);
  Vec6 home = model::home_pose(params::kDefault.geometry);
  std::mt19937_64 rng{11};

  EstimatorSetup setup() const { return EstimatorSetup{profile, values.estimation, leg_delay_s, values.estimators}; }
  double gauss() { return std::normal_distribution<double>(0.0, 1.0)(rng); }
  Vec6 legs_of(const Vec6& q) const {
    model::Legs legs;
    model::inverse_kinematics(geometry, q, legs);
    return legs.length_m;
  }
  // The sensors at pose q moving at qdot: legs with sigma_leg of noise, the IMU's angles and
  // its body rates plus a bias.
  Measurements measure(const Vec6& q, const Vec6& qdot, double sigma_leg, const Vec3& bias = Vec3::Zero()) {
    Measurements z;
    z.legs_m = legs_of(q);
    for (int i = 0; i < 6; ++i) z.legs_m(i) += sigma_leg * gauss();
    z.euler_rad = q.tail<3>();
    z.body_rate_rad_s = model::euler_to_omega_platform(q.tail<3>()) * qdot.tail<3>() + bias;
    z.has_legs = z.has_euler = z.has_rates = true;
    return z;
  }
  // Init at q and the learning window closed at rest.
  void settle(ComplementaryEstimator& e, const Vec6& q, const Vec3& bias = Vec3::Zero()) {
    ASSERT_EQ(e.init(legs_of(q), q.tail<3>()), EstimatorInit::ok);
    for (int k = 0; k < ComplementaryEstimator::kLearnSteps; ++k) {
      e.predict(Vec6::Zero());
      e.update(measure(q, Vec6::Zero(), 0.0, bias));
    }
    ASSERT_FALSE(e.learning_imu_offsets());
  }
};

TEST(ComplementaryEstimator, InitsOnTheLegsAtRestAndRefusesWhatTheyCannotBe) {
  Scene s;
  ComplementaryEstimator e(s.setup());
  EXPECT_FALSE(e.initialised());
  Vec6 legs = s.legs_of(s.home);
  legs(2) = kNaN;
  EXPECT_EQ(e.init(legs, Vec3::Zero()), EstimatorInit::invalid_input);
  legs(2) = s.geometry.leg_max_m + 0.05;  // beyond the stroke and its tolerance
  EXPECT_EQ(e.init(legs, Vec3::Zero()), EstimatorInit::invalid_input);
  EXPECT_EQ(e.init(s.legs_of(s.home), Vec3(kNaN, 0, 0)), EstimatorInit::invalid_input);
  EXPECT_FALSE(e.initialised());

  const Vec6 q = test::make_pose(0.01, -0.02, 0.36, 0.03, -0.02, 0.05);
  ASSERT_EQ(e.init(s.legs_of(q), q.tail<3>()), EstimatorInit::ok);
  EXPECT_TRUE(e.initialised());
  EXPECT_FALSE(e.fault());
  EXPECT_TRUE(e.learning_imu_offsets());
  EXPECT_LT((e.state().head<6>() - q).cwiseAbs().maxCoeff(), 1e-9);  // forward kinematics' tolerance
  EXPECT_EQ(e.state().tail<6>(), Vec6::Zero());
  EXPECT_EQ(e.rate_noise_ratio(), 0.0);  // not judged while the window is open
}

// Kalata's steady state of the alpha-beta filter is the covariance it reports: the spread of
// its estimate at rest under leg noise matches it. 20,000 steps give each variance to about
// 3 % (one sigma, for correlated samples); 25 % allows for the noise mapped onto the pose
// linearly (J at the pose) and the gyro's blend, which narrows the rotation rates.
TEST(ComplementaryEstimator, ItsSpreadAtRestIsTheCovarianceItReports) {
  Scene s;
  ComplementaryEstimator e(s.setup());
  s.settle(e, s.home);
  const double sigma = std::sqrt(s.values.estimation.leg_variance_m2);
  const int n = 20000;
  model::Vec12 sum = model::Vec12::Zero(), sq = model::Vec12::Zero();
  for (int k = 0; k < n; ++k) {
    e.predict(Vec6::Zero());
    Measurements z = s.measure(s.home, Vec6::Zero(), sigma);
    z.has_rates = false;  // the legs alone: the covariance is theirs
    z.has_euler = false;
    e.update(z);
    const model::Vec12 d = e.state() - (model::Vec12() << s.home, Vec6::Zero()).finished();
    sum += d;
    sq += d.cwiseAbs2();
  }
  for (int i = 0; i < 12; ++i) {
    const double var = sq(i) / n - (sum(i) / n) * (sum(i) / n);
    EXPECT_NEAR(var / e.covariance()(i, i), 1.0, 0.25) << "state " << i;
  }
  // Positive definite and symmetric, as a covariance is.
  EXPECT_LT((e.covariance() - e.covariance().transpose()).cwiseAbs().maxCoeff(), 1e-18);
  EXPECT_GT(e.covariance().ldlt().vectorD().minCoeff(), 0.0);
}

// On a constant-rate motion the alpha-beta filter has no lag: the pose error and the rate
// error vanish, the legs' delay included (they show the pose tau ago).
TEST(ComplementaryEstimator, FollowsARampWithoutLagWithTheLegsDelayed) {
  Scene s;
  s.leg_delay_s = 0.0075;
  ComplementaryEstimator e(s.setup());
  s.settle(e, s.home);
  Vec6 rate;
  rate << 0.004, -0.003, 0.002, 0.01, -0.008, 0.012;
  const double dt = s.profile.dt_s;
  for (int k = 1; k <= 1500; ++k) {
    const Vec6 q = s.home + rate * (k * dt);
    e.predict(Vec6::Zero());
    Measurements z = s.measure(q - rate * s.leg_delay_s, rate, 0.0);
    z.euler_rad = q.tail<3>();
    e.update(z);
  }
  const Vec6 q = s.home + rate * (1500 * dt);
  EXPECT_LT((e.state().head<3>() - q.head<3>()).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((e.state().segment<3>(3) - q.tail<3>()).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_LT((e.state().tail<6>() - rate).cwiseAbs().maxCoeff(), 1e-4);
}

// The gyro's bias is learnt while at rest and taken off its rates afterwards: a rotation's
// Euler rates come out right although every gyro frame carries the bias.
TEST(ComplementaryEstimator, LearnsTheGyroBiasAtRestAndTakesItOff) {
  Scene s;
  s.values.estimators.complementary.gyro_weight = 1.0;  // the gyro's rates alone
  ComplementaryEstimator e(s.setup());
  const Vec3 bias(0.004, -0.002, 0.003);
  s.settle(e, s.home, bias);
  EXPECT_LT((e.rate_bias_rad_s() - bias).cwiseAbs().maxCoeff(), 1e-12);
  Vec6 rate = Vec6::Zero();
  rate.tail<3>() << 0.02, -0.01, 0.015;
  Vec6 q = s.home;
  for (int k = 0; k < 50; ++k) {
    q += rate * s.profile.dt_s;
    e.predict(Vec6::Zero());
    e.update(s.measure(q, rate, 0.0, bias));
  }
  EXPECT_LT((e.state().tail<3>() - rate.tail<3>()).cwiseAbs().maxCoeff(), 2e-4);
  // A gyro far noisier than its figure is named once the window closes.
  ComplementaryEstimator noisy(s.setup());
  ASSERT_EQ(noisy.init(s.legs_of(s.home), Vec3::Zero()), EstimatorInit::ok);
  const double figure = std::sqrt(s.values.estimation.rate_variance_rad2_s2[0]);
  for (int k = 0; k < ComplementaryEstimator::kLearnSteps; ++k) {
    Measurements z = s.measure(s.home, Vec6::Zero(), 0.0);
    for (int i = 0; i < 3; ++i) z.body_rate_rad_s(i) = 5.0 * figure * s.gauss();
    noisy.update(z);
  }
  EXPECT_NEAR(noisy.rate_noise_ratio(), 5.0, 1.0);
  EXPECT_GT(noisy.rate_noise_ratio(), params::kMaxRateNoiseRatio);
}

// A NaN or infinity in any block, or in the command, is counted and changes nothing; the
// estimator never allocates.
TEST(ComplementaryEstimator, NonFiniteInputsAreCountedAndChangeNothing) {
  Scene s;
  ComplementaryEstimator e(s.setup());
  s.settle(e, s.home);
  const model::Vec12 before = e.state();
  Measurements z = s.measure(s.home, Vec6::Zero(), 0.0);
  z.legs_m(4) = kNaN;
  z.euler_rad(1) = std::numeric_limits<double>::infinity();
  z.body_rate_rad_s(0) = kNaN;
  test::AllocGuard guard;
  e.update(z);
  EXPECT_EQ(guard.count(), 0U);
  EXPECT_EQ(e.state(), before);
  EXPECT_EQ(e.legs().non_finite, 1U);
  EXPECT_EQ(e.euler().non_finite, 1U);
  EXPECT_EQ(e.rates().non_finite, 1U);
  EXPECT_FALSE(e.fault());
  Vec6 a = Vec6::Zero();
  a(3) = kNaN;
  e.predict(a);
  EXPECT_EQ(e.rejected_inputs(), 1U);
  EXPECT_EQ(e.state(), before);  // at rest, a coast changes nothing either
  Measurements none;             // nothing measured at all
  e.update(none);
  EXPECT_EQ(e.state(), before);
  EXPECT_EQ(e.legs().absent, 1U);
}

// The IMU's angles are blended in only within the gate; beyond it they are counted and left.
TEST(ComplementaryEstimator, ImuAnglesBeyondTheGateAreNotBlended) {
  Scene s;
  ComplementaryEstimator e(s.setup());
  s.settle(e, s.home);
  const std::uint32_t updates = e.euler().updates;
  Measurements z = s.measure(s.home, Vec6::Zero(), 0.0);
  z.euler_rad(0) += 2.0 * s.values.estimators.complementary.tilt_gate_rad;
  e.predict(Vec6::Zero());
  e.update(z);
  EXPECT_EQ(e.euler().gated, 1U);
  EXPECT_EQ(e.euler().updates, updates);
  EXPECT_LT(std::fabs(e.state()(3) - s.home(3)), 1e-12);
  EXPECT_EQ(e.health().gated_euler, 1U);
  // Within it, the measured roll is (1 - w_t) legs + w_t IMU, and alpha of that is taken.
  z.euler_rad(0) = s.home(3) + 0.01;
  e.predict(Vec6::Zero());
  e.update(z);
  const auto& own = s.values.estimators.complementary;
  EXPECT_NEAR(e.state()(3) - s.home(3), own.pose_gain * own.tilt_weight * 0.01, 1e-9);
}

// Legs no forward kinematics can solve are refused as gated; ten steps in a row of them (the
// estimate coasting for 0.1 s) is a fault the estimator latches until its next init.
TEST(ComplementaryEstimator, LegsWithoutAPoseFaultAfterTenStepsInARow) {
  Scene s;
  ComplementaryEstimator e(s.setup());
  s.settle(e, s.home);
  Measurements z = s.measure(s.home, Vec6::Zero(), 0.0);
  z.legs_m << 0.30, 0.60, 0.30, 0.60, 0.30, 0.60;  // no pose has these
  for (int k = 1; k < ComplementaryEstimator::kMaxFkMisses; ++k) {
    e.update(z);
    EXPECT_FALSE(e.fault()) << k;
  }
  EXPECT_EQ(e.legs().gated, static_cast<std::uint32_t>(ComplementaryEstimator::kMaxFkMisses - 1));
  e.update(s.measure(s.home, Vec6::Zero(), 0.0));  // one good step resets the count
  for (int k = 1; k < ComplementaryEstimator::kMaxFkMisses; ++k) e.update(z);
  EXPECT_FALSE(e.fault());
  e.update(z);
  EXPECT_TRUE(e.fault());
  const model::Vec12 at_fault = e.state();
  e.predict(Vec6::Ones());
  e.update(s.measure(s.home, Vec6::Zero(), 0.0));
  EXPECT_EQ(e.state(), at_fault);  // latched: nothing runs until init
  ASSERT_EQ(e.init(s.legs_of(s.home), Vec3::Zero()), EstimatorInit::ok);
  EXPECT_FALSE(e.fault());
}

// New parameters keep the state and act from the next step.
TEST(ComplementaryEstimator, ConfigureKeepsTheStateAndTakesTheNewGains) {
  Scene s;
  ComplementaryEstimator e(s.setup());
  s.settle(e, s.home);
  const model::Vec12 before = e.state();
  s.values.estimators.complementary.pose_gain = 1.0;
  s.values.estimators.complementary.rate_gain = 0.0;
  e.configure(s.setup());
  EXPECT_EQ(e.state(), before);
  const Vec6 q = test::make_pose(0.002, 0, 0, 0, 0, 0) + s.home;
  Measurements z = s.measure(q, Vec6::Zero(), 0.0);
  z.has_euler = z.has_rates = false;
  e.update(z);
  EXPECT_LT((e.state().head<6>() - q).cwiseAbs().maxCoeff(), 1e-9);  // alpha = 1: the legs' pose
  EXPECT_EQ(e.state().tail<6>(), Vec6::Zero());                      // beta = 0: no rate from it
}

}  // namespace
