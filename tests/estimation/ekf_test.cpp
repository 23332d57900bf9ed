// The EKF on synthetic data: the truth follows the filter's own process model (the sampled
// double integrator, paper eq. 15) driven by a PD law on the estimate plus process noise
// with the covariance Q of the default profile; the sensors add the noise of R. Under those
// conditions a consistent filter's NEES is chi-square with 12 degrees of freedom.
#include "estimation/ekf.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "model/kinematics.hpp"
#include "model/rotation.hpp"
#include "support/alloc_guard.hpp"

namespace {

using namespace stewart;
using estimation::Ekf;
using estimation::EkfConfig;
using estimation::Measurements;
using model::Mat12;
using model::Vec12;
using model::Vec3;
using model::Vec6;

struct Synthetic {
  EkfConfig cfg;
  std::mt19937_64 rng;
  Vec12 truth;
  double yaw_offset;
  Eigen::LLT<Mat12> q_chol;
  Vec3 rate_bias = Vec3::Zero();  // the gyro's constant error
  double rate_noise_scale = 1.0;  // the gyro's noise against the configured one

  Synthetic(const params::Profile& p, std::uint64_t seed, double yaw_offset_rad)
      : cfg(estimation::make_ekf_config(p)), rng(seed), truth(Vec12::Zero()), yaw_offset(yaw_offset_rad),
        q_chol(estimation::process_noise(cfg, 0.0)) {
    truth.head<6>() = cfg.home_pose;
  }
  double gauss() { return std::normal_distribution<double>(0.0, 1.0)(rng); }
  Vec12 process_noise() {
    Vec12 w;
    for (int i = 0; i < 12; ++i) w(i) = gauss();
    return q_chol.matrixL() * w;
  }
  void step(const Vec6& u) {
    const double dt = cfg.dt_s;
    truth.head<6>() += dt * truth.tail<6>();
    truth.tail<6>() += dt * u;
    truth += process_noise();
  }
  Measurements measure() {
    Measurements z;
    model::Legs legs;
    model::inverse_kinematics(cfg.geometry, truth.head<6>(), legs);
    for (int i = 0; i < 6; ++i) z.legs_m(i) = legs.length_m(i) + std::sqrt(cfg.leg_variance) * gauss();
    const Vec3 r = truth.segment<3>(3), rdot = truth.segment<3>(9);
    for (int k = 0; k < 3; ++k) z.euler_rad(k) = r(k) + std::sqrt(cfg.euler_variance(k)) * gauss();
    z.euler_rad.z() = model::wrap_angle(z.euler_rad.z() + yaw_offset);
    const Vec3 wp = model::euler_to_omega_platform(r) * rdot;
    for (int k = 0; k < 3; ++k)
      z.body_rate_rad_s(k) = wp(k) + rate_bias(k) + rate_noise_scale * std::sqrt(cfg.rate_variance(k)) * gauss();
    z.has_legs = z.has_euler = z.has_rates = true;
    return z;
  }
};

// A PD law on the estimate that keeps the truth near home while exciting every axis.
Vec6 excitation(const Vec12& xi_hat, const Vec6& home, double t) {
  Vec6 target = home;
  target(0) += 0.03 * std::sin(0.7 * t);
  target(3) += 0.1 * std::sin(1.3 * t);
  target(5) += 0.1 * std::cos(0.9 * t);
  return 20.0 * (target - xi_hat.head<6>()) - 8.0 * xi_hat.tail<6>();
}

Vec12 error(const Vec12& xi_hat, const Vec12& truth) {
  Vec12 e = xi_hat - truth;
  for (int k = 3; k < 6; ++k) e(k) = model::wrap_angle(e(k));
  return e;
}

TEST(Ekf, NeesIsInsideTheChiSquareBand) {
  constexpr int kRuns = 50, kSteps = 400, kSkip = 50;
  std::vector<double> nees_sum(kSteps, 0.0);
  for (int run = 0; run < kRuns; ++run) {
    Synthetic sim(params::kDefault, 1000 + run, 0.7);
    // The truth follows the rest Q: the filter must use that same Q to be consistent (the
    // motion schedule is a deliberate excess over it, tested on its own below).
    sim.cfg.moving_leg_speed_m_s = 0.0;
    Ekf ekf(sim.cfg);
    // Start from the truth's distribution: the initial error drawn from P_0.
    Vec12 xi0 = sim.truth;
    for (int i = 0; i < 12; ++i) xi0(i) += std::sqrt(sim.cfg.initial_variance(i)) * sim.gauss();
    ekf.init_state(xi0, sim.cfg.initial_variance.asDiagonal().toDenseMatrix(), sim.yaw_offset);
    for (int k = 0; k < kSteps; ++k) {
      const Vec6 u = excitation(ekf.state(), sim.cfg.home_pose, k * sim.cfg.dt_s);
      sim.step(u);
      ekf.predict(u);
      ekf.update(sim.measure());
      ASSERT_FALSE(ekf.fault());
      const Vec12 e = error(ekf.state(), sim.truth);
      nees_sum[static_cast<std::size_t>(k)] += e.dot(ekf.covariance().ldlt().solve(e));
    }
  }
  // The mean of kRuns NEES values times kRuns is chi-square with 12 kRuns dof: 95 % band
  // by the Wilson-Hilferty approximation (exact to ~1e-3 at 600 dof).
  const double dof = 12.0 * kRuns;
  const auto quantile = [dof](double z) {
    const double a = 2.0 / (9.0 * dof);
    return dof * std::pow(1.0 - a + z * std::sqrt(a), 3) / kRuns;
  };
  const double lo = quantile(-1.959964), hi = quantile(1.959964);
  int inside = 0;
  double mean = 0.0;
  for (int k = kSkip; k < kSteps; ++k) {
    const double m = nees_sum[static_cast<std::size_t>(k)] / kRuns;
    inside += (m >= lo && m <= hi) ? 1 : 0;
    mean += m / (kSteps - kSkip);
  }
  const double fraction = static_cast<double>(inside) / (kSteps - kSkip);
  std::printf("nees: mean %.2f (12 expected), band [%.2f, %.2f], %.1f %% of steps inside\n", mean, lo, hi,
              100.0 * fraction);
  EXPECT_GT(fraction, 0.85);  // 95 % expected; successive steps are correlated
  EXPECT_NEAR(mean, 12.0, 1.0);
}

TEST(Ekf, InitLearnsTheYawOffsetAndStartsAtRest) {
  Synthetic sim(params::kDefault, 7, -2.5);
  sim.truth(5) = 0.1;
  Ekf ekf(sim.cfg);
  const Measurements z = sim.measure();
  ASSERT_EQ(ekf.init(z.legs_m, z.euler_rad), estimation::EstimatorInit::ok);
  EXPECT_NEAR(ekf.yaw_offset_rad(), -2.5, 0.01);
  EXPECT_LT((ekf.state().head<6>() - sim.truth.head<6>()).cwiseAbs().maxCoeff(), 0.01);
  EXPECT_EQ(ekf.state().tail<6>(), Vec6::Zero());
}

TEST(Ekf, YawOffsetIsAveragedOverTheFirstSecond) {
  Synthetic sim(params::kDefault, 8, 1.2);
  Ekf ekf(sim.cfg);
  const Measurements z0 = sim.measure();
  ASSERT_EQ(ekf.init(z0.legs_m, z0.euler_rad), estimation::EstimatorInit::ok);
  for (int k = 0; k < Ekf::kLearnSteps + 20; ++k) {
    EXPECT_EQ(ekf.learning_imu_offsets(), k < Ekf::kLearnSteps);
    sim.step(Vec6::Zero());
    ekf.predict(Vec6::Zero());
    ekf.update(sim.measure());
  }
  // One sample has ~3 mrad of error (IMU noise plus the legs' yaw); 100 of them ~0.3 mrad.
  EXPECT_NEAR(ekf.yaw_offset_rad(), 1.2, 1e-3);
}

// The gyro's noise is measured in the same window as its bias: the spread of 100 samples at
// rest against the configured standard deviation. Its own error is ~7 % (1/sqrt(2 * 99)), and
// the largest of three axes is reported: the bounds are 4 sigma of that.
TEST(Ekf, GyroNoiseIsMeasuredWhileTheBiasIsLearned) {
  for (double scale : {1.0, 2.0, 4.0}) {
    for (std::uint64_t seed : {3U, 4U, 5U}) {
      Synthetic sim(params::kDefault, seed, 0.1);
      sim.rate_bias = Vec3(8.7e-4, -5e-4, 3e-4);
      sim.rate_noise_scale = scale;
      Ekf ekf(sim.cfg);
      const Measurements z0 = sim.measure();
      ASSERT_EQ(ekf.init(z0.legs_m, z0.euler_rad), estimation::EstimatorInit::ok);
      EXPECT_EQ(ekf.rate_noise_ratio(), 0.0);  // nothing measured yet
      for (int k = 0; k < Ekf::kLearnSteps; ++k) {
        ekf.predict(Vec6::Zero());
        ekf.update(sim.measure());
      }
      ASSERT_FALSE(ekf.learning_imu_offsets());
      EXPECT_GT(ekf.rate_noise_ratio(), scale * 0.85) << "scale " << scale << " seed " << seed;
      EXPECT_LT(ekf.rate_noise_ratio(), scale * 1.3) << "scale " << scale << " seed " << seed;
      // The firmware's bound lies between twice and four times the configured noise.
      EXPECT_EQ(ekf.rate_noise_ratio() > params::kMaxRateNoiseRatio, scale > 3.0) << scale;
    }
  }
}

TEST(Ekf, GyroBiasIsLearnedOverTheFirstSecondAndRemoved) {
  // The platform rests (the truth is not stepped: no process noise moves it).
  Synthetic sim(params::kDefault, 9, 0.3);
  sim.rate_bias = Vec3(8.7e-4, -5e-4, 3e-4);  // up to docs/hardware.md's 0.05 deg/s
  Ekf ekf(sim.cfg);
  const Measurements z0 = sim.measure();
  ASSERT_EQ(ekf.init(z0.legs_m, z0.euler_rad), estimation::EstimatorInit::ok);
  for (int k = 0; k < Ekf::kLearnSteps; ++k) {
    ekf.predict(Vec6::Zero());
    ekf.update(sim.measure());
  }
  ASSERT_FALSE(ekf.learning_imu_offsets());
  // 100 samples of 1.75 mrad/s noise: the mean is within 0.175 mrad/s (1 sigma); 4 sigma.
  EXPECT_LT((ekf.rate_bias_rad_s() - sim.rate_bias).cwiseAbs().maxCoeff(), 7e-4);
  // Only the step that ends the window fuses its rates (with the bias just learned).
  EXPECT_EQ(ekf.rates().updates, 1U) << "rates fused while the bias was being learned";
  // Held still for 4 s more: a bias left in would show as a steady rate estimate of its size
  // (the estimate follows the gyro's mean); removed, what is left is the learned mean's error.
  Vec3 mean_rate = Vec3::Zero();
  constexpr int kHold = 400;
  for (int k = 0; k < kHold; ++k) {
    ekf.predict(Vec6::Zero());
    ekf.update(sim.measure());
    mean_rate += ekf.state().segment<3>(9) / kHold;
  }
  EXPECT_GT(ekf.rates().updates, 350U);
  EXPECT_LT(mean_rate.cwiseAbs().maxCoeff(), 4e-4) << mean_rate.transpose();
}

TEST(Ekf, ProcessNoiseIsScheduledOnTheEstimatedLegSpeed) {
  const EkfConfig cfg = estimation::make_ekf_config(params::kDefault);
  ASSERT_GT(cfg.moving_leg_speed_m_s, 0.0);
  // The sigma, not the variance, is interpolated: halfway is the mean sigma squared.
  const Mat12 q0 = estimation::process_noise(cfg, 0.0), q1 = estimation::process_noise(cfg, 1.0);
  const Mat12 qh = estimation::process_noise(cfg, 0.5);
  const double dt2 = cfg.dt_s * cfg.dt_s;
  for (int i = 0; i < 6; ++i) {
    const double s0 = cfg.accel_sigma(i), s1 = cfg.accel_sigma_moving(i);
    EXPECT_NEAR(q0(i + 6, i + 6), cfg.process_floor(i + 6) + s0 * s0 * dt2, 1e-15);
    EXPECT_NEAR(q1(i + 6, i + 6), cfg.process_floor(i + 6) + s1 * s1 * dt2, 1e-15);
    EXPECT_NEAR(qh(i + 6, i + 6), cfg.process_floor(i + 6) + 0.25 * (s0 + s1) * (s0 + s1) * dt2, 1e-15);
  }
  EXPECT_EQ(Eigen::LLT<Mat12>(q0).info(), Eigen::Success);
  EXPECT_EQ(Eigen::LLT<Mat12>(q1).info(), Eigen::Success);

  Synthetic sim(params::kDefault, 10, 0.0);
  Ekf ekf(cfg);
  const Measurements z0 = sim.measure();
  ASSERT_EQ(ekf.init(z0.legs_m, z0.euler_rad), estimation::EstimatorInit::ok);
  ekf.predict(Vec6::Zero());
  EXPECT_EQ(ekf.motion_weight(), 0.0) << "before any legs update the platform is at rest";

  // A state moving in z, with a rate covariance too small for one legs update to change it.
  const auto weight_at = [&](double z_rate_m_s) {
    Vec12 xi = Vec12::Zero();
    xi.head<6>() = sim.truth.head<6>();
    xi(8) = z_rate_m_s;
    Vec12 var = cfg.initial_variance;
    var.tail<6>().setConstant(1e-14);
    ekf.init_state(xi, var.asDiagonal(), 0.0);
    Measurements z = sim.measure();
    z.has_euler = z.has_rates = false;
    ekf.update(z);
    ekf.predict(Vec6::Zero());
    return ekf.motion_weight();
  };
  // Every leg moves at about 0.8-0.9 of the platform's z rate at home.
  EXPECT_EQ(weight_at(2.0 * cfg.moving_leg_speed_m_s), 1.0);
  EXPECT_EQ(weight_at(-2.0 * cfg.moving_leg_speed_m_s), 1.0);
  const double slow = weight_at(0.25 * cfg.moving_leg_speed_m_s);
  EXPECT_GT(slow, 0.15);
  EXPECT_LT(slow, 0.3);
  EXPECT_EQ(weight_at(0.0), 0.0);
}

// Legs read through a filter that trails them (the fast loop's): a platform rolling at a
// constant 0.1 rad/s, its legs measured tau late. Told the delay, the filter estimates the
// roll where it is; not told, it trails by about rate x tau.
TEST(Ekf, DelayedLegsAreModelledNotTrailed) {
  constexpr double kRate = 0.1, kTau = 0.0075;
  const auto run = [&](double leg_delay_s) {
    Synthetic sim(params::kDefault, 7, 0.0);
    sim.cfg.leg_delay_s = leg_delay_s;
    Ekf ekf(sim.cfg);
    sim.truth(9) = kRate;
    Vec12 xi0 = sim.truth;
    ekf.init_state(xi0, sim.cfg.initial_variance.asDiagonal().toDenseMatrix(), 0.0);
    double sum = 0.0;
    int n = 0;
    for (int k = 0; k < 300; ++k) {
      sim.truth.head<6>() += sim.cfg.dt_s * sim.truth.tail<6>();  // no process noise: a clean ramp
      ekf.predict(Vec6::Zero());
      Measurements z;
      Vec6 lagged = sim.truth.head<6>() - kTau * sim.truth.tail<6>();
      model::Legs legs;
      model::inverse_kinematics(sim.cfg.geometry, lagged, legs);
      z.legs_m = legs.length_m;
      z.has_legs = true;  // the legs alone carry the pose here
      ekf.update(z);
      EXPECT_FALSE(ekf.fault());
      if (k >= 200) {
        sum += ekf.state()(3) - sim.truth(3);
        ++n;
      }
    }
    return sum / n;
  };
  const double modelled = run(kTau), ignored = run(0.0);
  EXPECT_LT(std::fabs(modelled), 0.05 * kRate * kTau) << modelled;
  EXPECT_NEAR(ignored, -kRate * kTau, 0.3 * kRate * kTau);
}

// The mean of n gyro frames weighs as n frames: after the same update, a four-frame mean
// leaves the rate's variance smaller than a single frame does, and a zero or negative
// count is taken as one.
TEST(Ekf, AveragedGyroFramesCountAsSeveral) {
  const auto posterior_roll_rate_variance = [](int frames) {
    Synthetic sim(params::kDefault, 3, 0.0);
    Ekf ekf(sim.cfg);
    ekf.init_state(sim.truth, sim.cfg.initial_variance.asDiagonal().toDenseMatrix(), 0.0);
    Measurements z;
    z.body_rate_rad_s.setZero();
    z.has_rates = true;
    z.rate_frames = frames;
    ekf.predict(Vec6::Zero());
    ekf.update(z);
    return ekf.covariance()(9, 9);
  };
  const double one = posterior_roll_rate_variance(1);
  EXPECT_LT(posterior_roll_rate_variance(4), 0.5 * one);
  EXPECT_EQ(posterior_roll_rate_variance(0), one);
  EXPECT_EQ(posterior_roll_rate_variance(-3), one);
}

TEST(Ekf, ConvergesFromFiveCentimetresAndATenthOfARadian) {
  Synthetic sim(params::kDefault, 11, 0.3);
  Ekf ekf(sim.cfg);
  Vec12 xi0 = sim.truth;
  xi0.head<3>() += Vec3(0.05, -0.05, 0.05);
  xi0.segment<3>(3) += Vec3(0.1, -0.1, 0.1);
  Vec12 var = sim.cfg.initial_variance;
  var.head<3>().setConstant(0.05 * 0.05);
  var.segment<3>(3).setConstant(0.1 * 0.1);
  ekf.init_state(xi0, var.asDiagonal().toDenseMatrix(), sim.yaw_offset);
  for (int k = 0; k < 100; ++k) {  // 1 s
    const Vec6 u = excitation(ekf.state(), sim.cfg.home_pose, k * sim.cfg.dt_s);
    sim.step(u);
    ekf.predict(u);
    ekf.update(sim.measure());
  }
  const Vec12 e = error(ekf.state(), sim.truth);
  // From 50 mm and 100 mrad to the filter's own steady-state accuracy (~1 mm, ~2 mrad):
  // the error is consistent with P (NEES below the 99.9 % chi-square quantile, 32.9).
  EXPECT_LT(e.head<3>().cwiseAbs().maxCoeff(), 3e-3);
  EXPECT_LT(e.segment<3>(3).cwiseAbs().maxCoeff(), 5e-3);
  EXPECT_LT(e.dot(ekf.covariance().ldlt().solve(e)), 32.9);
  EXPECT_FALSE(ekf.fault());
}

TEST(Ekf, ReanchorsOnTheLegsWhenTheEstimateIsFarOff) {
  // A start 5 cm away with a covariance that does not admit it: the legs block is gated,
  // and after kReanchorAfterGated steps the pose is re-anchored on forward kinematics.
  Synthetic sim(params::kDefault, 12, 0.0);
  Ekf ekf(sim.cfg);
  Vec12 xi0 = sim.truth;
  xi0(0) += 0.05;
  ekf.init_state(xi0, sim.cfg.initial_variance.asDiagonal().toDenseMatrix() * 0.01, 0.0);
  for (int k = 0; k < 50; ++k) {
    sim.step(Vec6::Zero());
    ekf.predict(Vec6::Zero());
    ekf.update(sim.measure());
  }
  EXPECT_GE(ekf.legs().gated, static_cast<std::uint32_t>(Ekf::kReanchorAfterGated));
  EXPECT_EQ(ekf.reanchors(), 1U);
  EXPECT_LT(std::fabs(ekf.state()(0) - sim.truth(0)), 2e-3);
}

TEST(Ekf, ImuDropoutKeepsTrackingOnTheLegs) {
  Synthetic sim(params::kDefault, 13, 0.2);
  Ekf ekf(sim.cfg);
  const Measurements z0 = sim.measure();
  ASSERT_EQ(ekf.init(z0.legs_m, z0.euler_rad), estimation::EstimatorInit::ok);
  double worst = 0.0;
  for (int k = 0; k < 300; ++k) {
    const Vec6 u = excitation(ekf.state(), sim.cfg.home_pose, k * sim.cfg.dt_s);
    sim.step(u);
    ekf.predict(u);
    Measurements z = sim.measure();
    if (k >= 100 && k < 200) z.has_euler = z.has_rates = false;  // one second without IMU
    ekf.update(z);
    if (k >= 100 && k < 200) {
      // Worst pose error in units of the filter's own standard deviations.
      const Vec12 e = error(ekf.state(), sim.truth);
      for (int i = 0; i < 6; ++i) worst = std::fmax(worst, std::fabs(e(i)) / std::sqrt(ekf.covariance()(i, i)));
    }
  }
  EXPECT_EQ(ekf.euler().absent, 100U);
  EXPECT_EQ(ekf.rates().absent, 100U);
  // The legs alone determine the pose: the estimate stays consistent with P (a 5 sigma
  // excursion in 600 samples has a probability of ~3e-4).
  EXPECT_LT(worst, 5.0);
  EXPECT_FALSE(ekf.fault());
}

TEST(Ekf, NonFiniteMeasurementsAreRejectedAndChangeNothing) {
  Synthetic sim(params::kDefault, 14, 0.0);
  Ekf ekf(sim.cfg);
  const Measurements z0 = sim.measure();
  ASSERT_EQ(ekf.init(z0.legs_m, z0.euler_rad), estimation::EstimatorInit::ok);
  ekf.predict(Vec6::Zero());
  const Vec12 before = ekf.state();
  const Mat12 p_before = ekf.covariance();
  Measurements z = sim.measure();
  z.legs_m(2) = NAN;
  z.euler_rad(0) = INFINITY;
  z.body_rate_rad_s(1) = -NAN;
  ekf.update(z);
  EXPECT_EQ(ekf.state(), before);
  EXPECT_EQ(ekf.covariance(), p_before);
  EXPECT_EQ(ekf.legs().non_finite, 1U);
  EXPECT_EQ(ekf.euler().non_finite, 1U);
  EXPECT_EQ(ekf.rates().non_finite, 1U);
  ekf.predict(Vec6::Constant(NAN));
  EXPECT_EQ(ekf.rejected_inputs(), 1U);
  EXPECT_TRUE(ekf.state().allFinite());
  EXPECT_EQ(ekf.init(Vec6::Constant(NAN), Vec3::Zero()), estimation::EstimatorInit::invalid_input);
  EXPECT_EQ(ekf.init(Vec6::Constant(5.0), Vec3::Zero()), estimation::EstimatorInit::invalid_input);
  EXPECT_EQ(ekf.init(Vec6::Constant(0.2), Vec3::Zero()), estimation::EstimatorInit::invalid_input);
}

TEST(Ekf, OutliersAreGatedAndCounted) {
  Synthetic sim(params::kDefault, 15, 0.0);
  Ekf ekf(sim.cfg);
  const Measurements z0 = sim.measure();
  ASSERT_EQ(ekf.init(z0.legs_m, z0.euler_rad), estimation::EstimatorInit::ok);
  for (int k = 0; k < 100; ++k) {
    sim.step(Vec6::Zero());
    ekf.predict(Vec6::Zero());
    Measurements z = sim.measure();
    if (k % 10 == 5) {
      z.legs_m(1) += 0.02;    // a 2 cm spike on one potentiometer
      z.euler_rad(1) += 0.2;  // a 0.2 rad glitch of the IMU
    }
    ekf.update(z);
  }
  EXPECT_EQ(ekf.legs().gated, 10U);
  EXPECT_EQ(ekf.euler().gated, 10U);
  const Vec12 e = error(ekf.state(), sim.truth);
  EXPECT_LT(e.dot(ekf.covariance().ldlt().solve(e)), 32.9) << "outliers leaked into the state";
  EXPECT_EQ(ekf.reanchors(), 0U);
}

TEST(Ekf, BrokenCovarianceRaisesTheFault) {
  params::Profile broken = params::kDefault;
  EkfConfig cfg = estimation::make_ekf_config(broken);
  cfg.process_floor = -Vec12::Ones();  // a negative process noise destroys P
  Synthetic sim(params::kDefault, 16, 0.0);
  Ekf ekf(cfg);
  const Measurements z0 = sim.measure();
  ASSERT_EQ(ekf.init(z0.legs_m, z0.euler_rad), estimation::EstimatorInit::ok);
  EXPECT_FALSE(ekf.fault());
  ekf.predict(Vec6::Zero());
  EXPECT_TRUE(ekf.fault());
  const Vec12 frozen = ekf.state();
  ekf.update(sim.measure());  // a faulted filter changes nothing until re-initialised
  EXPECT_EQ(ekf.state(), frozen);
  ASSERT_EQ(Ekf(estimation::make_ekf_config(params::kDefault)).init(z0.legs_m, z0.euler_rad),
            estimation::EstimatorInit::ok);
}

TEST(Ekf, PaperProfileRunsOnTheSameData) {
  Synthetic sim(params::kDefault, 17, 0.0);
  Ekf ekf(estimation::make_ekf_config(params::kPaper));
  const Measurements z0 = sim.measure();
  ASSERT_EQ(ekf.init(z0.legs_m, z0.euler_rad), estimation::EstimatorInit::ok);
  for (int k = 0; k < 200; ++k) {
    const Vec6 u = excitation(ekf.state(), sim.cfg.home_pose, k * sim.cfg.dt_s);
    sim.step(u);
    ekf.predict(u);
    ekf.update(sim.measure());
  }
  EXPECT_FALSE(ekf.fault());
  // The paper's unit-scale R trusts the sensors little: looser, but still bounded.
  EXPECT_LT(error(ekf.state(), sim.truth).head<6>().norm(), 0.05);
}

TEST(Ekf, PredictAndUpdateAllocateNothing) {
  Synthetic sim(params::kDefault, 18, 0.0);
  Ekf ekf(sim.cfg);
  const Measurements z = sim.measure();
  ASSERT_EQ(ekf.init(z.legs_m, z.euler_rad), estimation::EstimatorInit::ok);
  stewart::test::AllocGuard guard;
  for (int k = 0; k < 10; ++k) {
    ekf.predict(Vec6::Zero());
    ekf.update(z);
  }
  EXPECT_EQ(guard.count(), 0U);
}

}  // namespace
