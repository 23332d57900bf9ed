#include "estimation/estimators/complementary_estimator.hpp"

#include <cmath>

#include "model/forward_kinematics.hpp"
#include "model/kinematics.hpp"
#include "model/linalg.hpp"
#include "model/rotation.hpp"

namespace stewart::estimation {

namespace idx = model::idx;

ComplementaryEstimator::ComplementaryEstimator(const EstimatorSetup& s) noexcept { configure(s); }

void ComplementaryEstimator::configure(const EstimatorSetup& s) noexcept {
  geometry_ = model::make_geometry(s.profile.geometry);
  fk_ = s.profile.fk;
  home_pose_ = model::home_pose(s.profile.geometry);
  dt_s_ = s.profile.dt_s;
  leg_delay_s_ = s.leg_delay_s;
  leg_variance_ = s.noise.leg_variance_m2;
  for (int k = 0; k < 3; ++k) rate_variance_(k) = s.noise.rate_variance_rad2_s2[k];
  for (int i = 0; i < 12; ++i) initial_variance_(i) = s.noise.initial_variance[i];
  const auto& own = s.params.complementary;
  alpha_ = own.pose_gain;
  beta_ = own.rate_gain;
  gyro_weight_ = own.gyro_weight;
  tilt_weight_ = own.tilt_weight;
  tilt_gate_rad_ = own.tilt_gate_rad;
}

EstimatorInit ComplementaryEstimator::init(const model::Vec6& legs_m, const model::Vec3& euler_rad) noexcept {
  if (!legs_m.allFinite() || !euler_rad.allFinite()) return EstimatorInit::invalid_input;
  const double lo = geometry_.leg_min_m - kInitStrokeTolerance_m;
  const double hi = geometry_.leg_max_m + kInitStrokeTolerance_m;
  if ((legs_m.array() < lo).any() || (legs_m.array() > hi).any()) return EstimatorInit::invalid_input;
  const model::FkResult fk = model::forward_kinematics(geometry_, fk_, legs_m, home_pose_);
  if (!fk.converged()) return EstimatorInit::fk_failed;
  xi_.setZero();
  xi_.head<6>() = fk.pose;
  p_ = initial_variance_.asDiagonal();
  rate_bias_.setZero();
  rate_bias_variance_.setZero();
  rate_window_.clear();
  learn_steps_ = 0;
  fk_misses_ = 0;
  legs_ = euler_ = rates_ = BlockCounters{};
  rejected_inputs_ = 0;
  initialised_ = true;
  fault_ = false;
  return EstimatorInit::ok;
}

void ComplementaryEstimator::predict(const model::Vec6& accel_cmd) noexcept {
  if (!initialised_ || fault_) return;
  model::Vec6 a = accel_cmd;
  if (!a.allFinite()) {
    ++rejected_inputs_;
    a.setZero();  // coast at constant rates rather than not at all
  }
  xi_.head<6>() += dt_s_ * xi_.tail<6>() + 0.5 * dt_s_ * dt_s_ * a;
  xi_.tail<6>() += dt_s_ * a;
}

void ComplementaryEstimator::update(const Measurements& z) noexcept {
  if (!initialised_ || fault_) return;
  const bool learning = learning_imu_offsets();

  // The IMU's roll and pitch first: blended into the legs' angles, they make one measured
  // pose. (Pulled into the estimate on their own, they would fight the legs' integrator on
  // the rates: a constant IMU offset would be estimated as a constant rate.)
  double tilt[2] = {0.0, 0.0};
  if (!z.has_euler) {
    ++euler_.absent;
  } else if (!z.euler_rad.allFinite()) {
    ++euler_.non_finite;
  } else {
    bool inside = true;
    for (int k = 0; k < 2; ++k) {
      tilt[k] = model::wrap_angle(z.euler_rad(k) - xi_(idx::kRoll + k));
      inside = inside && std::fabs(tilt[k]) <= tilt_gate_rad_;
    }
    if (inside) {
      ++euler_.updates;
    } else {
      ++euler_.gated;
      tilt[0] = tilt[1] = 0.0;
    }
  }

  if (!z.has_legs) {
    ++legs_.absent;
  } else if (!z.legs_m.allFinite()) {
    ++legs_.non_finite;
  } else {
    const model::FkResult fk = model::forward_kinematics(geometry_, fk_, z.legs_m, xi_.head<6>());
    if (!fk.converged()) {
      ++legs_.gated;
      if (++fk_misses_ >= kMaxFkMisses) fault_ = true;
    } else {
      fk_misses_ = 0;
      // The legs show where the platform was leg_delay_s ago.
      model::Vec6 r = fk.pose - (xi_.head<6>() - leg_delay_s_ * xi_.tail<6>());
      for (int k = idx::kRoll; k <= idx::kYaw; ++k) r(k) = model::wrap_angle(r(k));
      // The IMU's angles are the estimate plus tilt: the measured pose's roll and pitch are
      // (1 - w_t) legs + w_t IMU.
      for (int k = 0; k < 2; ++k) r(idx::kRoll + k) += tilt_weight_ * (tilt[k] - r(idx::kRoll + k));
      xi_.head<6>() += alpha_ * r;
      xi_.tail<6>() += (beta_ / dt_s_) * r;
      ++legs_.updates;
      refresh_covariance(fk.pose);
    }
  }

  if (!z.has_rates) {
    ++rates_.absent;
  } else if (!z.body_rate_rad_s.allFinite()) {
    ++rates_.non_finite;
  } else {
    const model::Vec3 variance = rate_variance_ / (z.rate_frames > 1 ? static_cast<double>(z.rate_frames) : 1.0);
    if (learning) {
      rate_window_.add(z.body_rate_rad_s, variance);
    } else {
      // E_P is singular only at a pitch of 90 degrees, far outside any Stewart platform's
      // workspace; a solve that fails or is not finite there is refused as a gated sample.
      const model::Lu<3> e(model::euler_to_omega_platform(xi_.segment<3>(idx::kRoll)));
      const model::Vec3 rdot = e.ok() ? e.solve(model::Vec3(z.body_rate_rad_s - rate_bias_)) : model::Vec3::Zero();
      if (!e.ok() || !rdot.allFinite()) {
        ++rates_.gated;
      } else {
        auto rates = xi_.segment<3>(idx::kRate + idx::kRoll);
        rates = (1.0 - gyro_weight_) * rates + gyro_weight_ * rdot;
        ++rates_.updates;
      }
    }
  }

  if (learning && ++learn_steps_ == kLearnSteps) rate_window_.close(rate_bias_, rate_bias_variance_);
  if (!xi_.allFinite() || !p_.allFinite()) fault_ = true;
}

void ComplementaryEstimator::steady_state_factors(double alpha, double beta, double& pose, double& cross,
                                                  double& rate) noexcept {
  const double d = alpha * (4.0 - 2.0 * alpha - beta);
  pose = (2.0 * alpha * alpha + 2.0 * beta - 3.0 * alpha * beta) / d;
  cross = beta * (2.0 * alpha - beta) / d;
  rate = 2.0 * beta * beta / d;
}

void ComplementaryEstimator::refresh_covariance(const model::Vec6& pose) noexcept {
  model::Legs legs;
  model::inverse_kinematics(geometry_, pose, legs);
  const model::Mat6 jq = model::leg_pose_jacobian(legs, pose.tail<3>());
  const model::Lu<6> normal(jq.transpose() * jq);
  if (!normal.ok()) return;  // a singular pose: keep the last
  const model::Mat6 rq = leg_variance_ * normal.inverse();
  if (!rq.allFinite()) return;
  double f_pose = 0.0, f_cross = 0.0, f_rate = 0.0;
  steady_state_factors(alpha_, beta_, f_pose, f_cross, f_rate);
  p_.topLeftCorner<6, 6>() = f_pose * rq;
  p_.topRightCorner<6, 6>() = (f_cross / dt_s_) * rq;
  p_.bottomLeftCorner<6, 6>() = (f_cross / dt_s_) * rq;
  p_.bottomRightCorner<6, 6>() = (f_rate / (dt_s_ * dt_s_)) * rq;
}

}  // namespace stewart::estimation
