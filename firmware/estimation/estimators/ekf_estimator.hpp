// The paper's EKF (estimation/ekf.hpp) behind the estimator interface: the filter itself,
// unchanged, built from the setup's noise figures and leg delay.
#pragma once

#include "estimation/ekf.hpp"
#include "estimation/estimator.hpp"

namespace stewart::estimation {

class EkfEstimator {
 public:
  explicit EkfEstimator(const EstimatorSetup& s) noexcept : ekf_(config_of(s)) {}
  void configure(const EstimatorSetup& s) noexcept { ekf_.set_config(config_of(s)); }
  EstimatorInit init(const Vec6& legs_m, const Vec3& euler_rad) noexcept { return ekf_.init(legs_m, euler_rad); }
  void predict(const Vec6& accel_cmd) noexcept { ekf_.predict(accel_cmd); }
  void update(const Measurements& z) noexcept { ekf_.update(z); }

  const Vec12& state() const noexcept { return ekf_.state(); }
  const Mat12& covariance() const noexcept { return ekf_.covariance(); }
  bool initialised() const noexcept { return ekf_.initialised(); }
  bool fault() const noexcept { return ekf_.fault(); }
  bool learning_imu_offsets() const noexcept { return ekf_.learning_imu_offsets(); }
  double rate_noise_ratio() const noexcept { return ekf_.rate_noise_ratio(); }
  const Vec3& rate_bias_rad_s() const noexcept { return ekf_.rate_bias_rad_s(); }
  EstimatorHealth health() const noexcept {
    return EstimatorHealth{ekf_.legs().gated, ekf_.euler().gated, ekf_.rates().gated, ekf_.reanchors()};
  }

  const Ekf& filter() const noexcept { return ekf_; }

 private:
  static EkfConfig config_of(const EstimatorSetup& s) noexcept {
    EkfConfig c = make_ekf_config(s.profile, s.noise);
    c.leg_delay_s = s.leg_delay_s;
    return c;
  }

  Ekf ekf_;
};

}  // namespace stewart::estimation
