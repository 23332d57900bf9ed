// A complementary estimator, written only against the estimator interface: the legs' forward
// kinematics carry the pose (they are the platform's most accurate sensor, and drift-free),
// an alpha-beta filter on it gives the rates, the gyro's Euler rates are blended into the
// rotation rates (fast, but biased: the bias is learnt in INIT), and the IMU's roll and pitch
// are blended into the legs' angles a little. No dynamic model and no Kalman gain: a
// baseline against which the EKF's model and covariances are measured.
//
//   predict   q += dt qdot + dt^2/2 a,  qdot += dt a       (a: the controller's command)
//   measured  z = FK(legs), its roll and pitch (1 - w_t) FK + w_t IMU (the IMU's unless
//             further from the estimate than the gate)
//   legs      r = z - (q - tau qdot);  q += alpha r,  qdot += (beta / dt) r
//   rates     rdot = (1 - w_g) rdot + w_g E_P(r)^-1 (omega - bias)
//
// Its covariance is the alpha-beta filter's steady state (Kalata's) for the legs' noise mapped
// onto the pose, R_q = sigma_l^2 (Jq^T Jq)^-1 at the current pose: what the filter's error
// would be from the legs alone, so that a controller reading it sees the right order.
// Forward kinematics that fails kMaxFkMisses steps in a row (the estimate coasting on the
// prediction for 0.1 s) or a non-finite state is fault().
#pragma once

#include <cstdint>

#include "estimation/estimator.hpp"
#include "estimation/rate_bias_window.hpp"
#include "model/geometry.hpp"
#include "model/types.hpp"

namespace stewart::estimation {

class ComplementaryEstimator {
 public:
  explicit ComplementaryEstimator(const EstimatorSetup& s) noexcept;
  void configure(const EstimatorSetup& s) noexcept;
  EstimatorInit init(const model::Vec6& legs_m, const model::Vec3& euler_rad) noexcept;
  void predict(const model::Vec6& accel_cmd) noexcept;
  void update(const Measurements& z) noexcept;

  const model::Vec12& state() const noexcept { return xi_; }
  const model::Mat12& covariance() const noexcept { return p_; }
  bool initialised() const noexcept { return initialised_; }
  bool fault() const noexcept { return fault_; }
  bool learning_imu_offsets() const noexcept { return learn_steps_ < kLearnSteps; }
  double rate_noise_ratio() const noexcept { return learning_imu_offsets() ? 0.0 : rate_window_.noise_ratio(); }
  EstimatorHealth health() const noexcept { return EstimatorHealth{legs_.gated, euler_.gated, rates_.gated, 0}; }

  const BlockCounters& legs() const noexcept { return legs_; }
  const BlockCounters& euler() const noexcept { return euler_; }
  const BlockCounters& rates() const noexcept { return rates_; }
  const model::Vec3& rate_bias_rad_s() const noexcept { return rate_bias_; }
  std::uint32_t rejected_inputs() const noexcept { return rejected_inputs_; }

  static constexpr int kLearnSteps = 100;  // 1 s at 100 Hz, as the EKF's
  static constexpr int kMaxFkMisses = 10;  // 0.1 s at 100 Hz
  // The steady-state covariance's factors (pose, pose-rate, rate) for alpha and beta, in
  // units of R_q, R_q / dt and R_q / dt^2.
  static void steady_state_factors(double alpha, double beta, double& pose, double& cross, double& rate) noexcept;

 private:
  void refresh_covariance(const model::Vec6& pose) noexcept;

  model::JointGeometry geometry_;
  params::ForwardKinematics fk_;
  model::Vec6 home_pose_;
  double dt_s_;
  double leg_delay_s_;
  double leg_variance_;
  model::Vec3 rate_variance_;
  model::Vec12 initial_variance_;
  double alpha_, beta_, gyro_weight_, tilt_weight_, tilt_gate_rad_;

  model::Vec12 xi_ = model::Vec12::Zero();
  model::Mat12 p_ = model::Mat12::Identity();
  model::Vec3 rate_bias_ = model::Vec3::Zero();
  model::Vec3 rate_bias_variance_ = model::Vec3::Zero();
  RateBiasWindow rate_window_;
  int learn_steps_ = kLearnSteps;
  int fk_misses_ = 0;
  bool initialised_ = false;
  bool fault_ = false;
  BlockCounters legs_, euler_, rates_;
  std::uint32_t rejected_inputs_ = 0;
};

}  // namespace stewart::estimation
