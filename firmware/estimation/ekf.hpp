// The EKF of docs/architecture.md section 3: 12 states xi = [q; qdot] (Euler rates), the paper's
// sampled double integrator as process model (eq. 15), three measurement blocks with
// analytic Jacobians, updated one after the other:
//   legs    s(q) - tau J qdot, 6 values, Jacobian [J, -tau J] (J = ds/dq; tau: leg_delay_s)
//   euler   [roll, pitch, yaw + yaw_offset] from the IMU, the yaw offset learned at init
//   rates   omega_p = E_P(r) rdot + rate_bias, the IMU's body rates, the bias learned at init
// A block that is absent or carries a non-finite value is skipped (and counted); one whose
// normalised innovation exceeds its chi-square gate is rejected (and counted). Covariance
// updates use the Joseph form and are symmetrised; a covariance that stops being positive
// definite, or a non-finite state, latches the fault until the next init.
#pragma once

#include <cstdint>

#include "estimation/estimator.hpp"
#include "estimation/measurements.hpp"
#include "estimation/rate_bias_window.hpp"
#include "model/geometry.hpp"
#include "model/types.hpp"
#include "params/profile.hpp"

namespace stewart::estimation {

using model::Mat12;
using model::Vec12;
using model::Vec3;
using model::Vec6;

struct EkfConfig {
  model::JointGeometry geometry;
  params::ForwardKinematics fk;
  model::Vec6 home_pose;  // the forward-kinematics guess at init
  double dt_s;
  Vec12 process_floor;          // diag part of Q
  Vec6 accel_sigma;             // white-noise acceleration with the legs at rest
  Vec6 accel_sigma_moving;      // ... at and above moving_leg_speed_m_s
  double moving_leg_speed_m_s;  // <= 0: the rest sigma always
  double leg_variance;          // R of each leg
  // How far behind the pose the measured legs are: the fast loop's position filter delays
  // a leg moving at a constant rate by this much (fastloop::position_lag_s). The legs are
  // predicted as s(q) - leg_delay_s J qdot, so that a moving platform is not estimated where
  // it was (at 0.1 rad/s, the sine's rate, 7.5 ms are 0.75 mrad).
  double leg_delay_s = 0.0;
  Vec3 euler_variance;
  Vec3 rate_variance;
  Vec12 initial_variance;  // diag(P_0)
  double gate_legs, gate_euler, gate_rates;
};

EkfConfig make_ekf_config(const params::Profile& p);
// The profile's model with other noise figures (the parameter store's).
EkfConfig make_ekf_config(const params::Profile& p, const params::Estimation& e);

// Q for a motion weight w in [0, 1]: the floor plus, per axis, the white-noise-acceleration
// block of sigma = (1 - w) accel_sigma + w accel_sigma_moving.
Mat12 process_noise(const EkfConfig& c, double motion_weight);

class Ekf {
 public:
  explicit Ekf(const EkfConfig& c) : cfg_(c) {}
  // New noise figures and gates (a parameter change); the state and covariance stay.
  void set_config(const EkfConfig& c) { cfg_ = c; }

  // State from forward kinematics of the legs, at rest. Two constant IMU offsets are then
  // learned over the first kLearnSteps Euler samples while the platform rests: the yaw
  // offset (the IMU's heading reference against {B}) as the mean of IMU yaw - estimated
  // yaw, and the gyro bias as the mean of the measured body rates. Neither IMU yaw
  // nor rates are fused meanwhile (the legs carry the pose); afterwards each offset's
  // remaining uncertainty is added to its measurement variance. A gyro bias left in the
  // rates would be fused as motion the legs deny: a constant rate error in the estimate.
  EstimatorInit init(const Vec6& legs_m, const Vec3& euler_rad);
  // Starts from a given state and covariance (a restart from saved state, or a test that
  // needs a known initial error). A covariance that is not positive definite sets the fault.
  void init_state(const Vec12& xi, const Mat12& p, double yaw_offset_rad, const Vec3& rate_bias_rad_s = Vec3::Zero());
  // xi = A_d xi + B_d u (u: commanded Euler-rate accelerations), P = A_d P A_d^T + Q, Q
  // interpolated between its rest and moving values by the fastest estimated leg speed.
  void predict(const Vec6& accel_cmd);
  // The three blocks in turn; each one absent, non-finite or gated leaves xi and P alone.
  void update(const Measurements& z);

  const Vec12& state() const { return xi_; }
  const Mat12& covariance() const { return p_; }
  bool initialised() const { return initialised_; }
  bool fault() const { return fault_; }
  double yaw_offset_rad() const { return yaw_offset_; }
  const Vec3& rate_bias_rad_s() const { return rate_bias_; }
  bool learning_imu_offsets() const { return yaw_learn_count_ < kLearnSteps; }
  // The gyro's spread over the learning window against the noise configured for it: the
  // largest over the three axes of measured / configured standard deviation (0 while the
  // window is open, or when it closed with fewer than two rate samples).
  double rate_noise_ratio() const;
  const BlockCounters& legs() const { return legs_; }
  const BlockCounters& euler() const { return euler_; }
  const BlockCounters& rates() const { return rates_; }
  std::uint32_t rejected_inputs() const { return rejected_inputs_; }
  // Times the pose was re-anchored on forward kinematics after the legs block had been
  // gated kReanchorAfterGated steps in a row.
  std::uint32_t reanchors() const { return reanchors_; }
  // Weight of the moving process noise in the last predict, 0 (at rest) to 1.
  double motion_weight() const { return motion_weight_; }

  static constexpr int kReanchorAfterGated = 10;  // 0.1 s at 100 Hz
  static constexpr int kLearnSteps = 100;         // 1 s at 100 Hz
  // How far outside the stroke an initial leg length may read (calibration error) before
  // init refuses it.
  static constexpr double kStrokeTolerance_m = kInitStrokeTolerance_m;

 private:
  template <int M>
  void update_block(const Eigen::Matrix<double, M, 1>& innovation, const Eigen::Matrix<double, M, 12>& h,
                    const Eigen::Matrix<double, M, M>& r, double gate, BlockCounters& counters);
  void check_health();
  void reanchor(const Vec6& legs_m);
  void finish_learning();
  // Everything init and init_state set alike; learn_offsets opens the learning window.
  void start(const Vec12& xi, const Mat12& p, double yaw_offset_rad, const Vec3& rate_bias_rad_s, bool learn_offsets);

  EkfConfig cfg_;
  Vec12 xi_ = Vec12::Zero();
  Mat12 p_ = Mat12::Identity();
  double yaw_offset_ = 0.0;
  int yaw_learn_count_ = kLearnSteps;  // Euler samples averaged so far; kLearnSteps = done
  double yaw_learn_sum_ = 0.0;         // sum of wrapped (IMU yaw - first offset - yaw)
  double yaw_learn_variance_ = 0.0;    // sum of the samples' variances
  double yaw_offset_variance_ = 0.0;   // added to R of the yaw measurement
  Vec3 rate_bias_ = Vec3::Zero();
  RateBiasWindow rate_window_;              // the rates measured in the learning window
  Vec3 rate_bias_variance_ = Vec3::Zero();  // added to R of the rates
  bool initialised_ = false;
  bool fault_ = false;
  BlockCounters legs_, euler_, rates_;
  std::uint32_t rejected_inputs_ = 0;  // non-finite accel_cmd given to predict
  std::uint32_t reanchors_ = 0;
  double motion_weight_ = 0.0;
  int legs_gated_in_a_row_ = 0;
  // The leg-length Jacobian of the last legs update: leg speeds from the estimated rates.
  model::Mat6 leg_jacobian_ = model::Mat6::Zero();
};

}  // namespace stewart::estimation
