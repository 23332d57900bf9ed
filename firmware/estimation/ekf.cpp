#include "estimation/ekf.hpp"

#include <cmath>

#include "model/forward_kinematics.hpp"
#include "model/kinematics.hpp"
#include "model/linalg.hpp"
#include "model/rotation.hpp"

namespace stewart::estimation {

namespace idx = model::idx;

EkfConfig make_ekf_config(const params::Profile& p) { return make_ekf_config(p, p.estimation); }

EkfConfig make_ekf_config(const params::Profile& p, const params::Estimation& e) {
  EkfConfig c{};
  c.geometry = model::make_geometry(p.geometry);
  c.fk = p.fk;
  c.home_pose = model::home_pose(p.geometry);
  c.dt_s = p.dt_s;
  for (int i = 0; i < 12; ++i) c.process_floor(i) = e.process_diag[i];
  for (int i = 0; i < 6; ++i) {
    c.accel_sigma(i) = e.process_accel_sigma[i];
    c.accel_sigma_moving(i) = e.process_accel_sigma_moving[i];
  }
  c.moving_leg_speed_m_s = e.moving_leg_speed_m_s;
  c.leg_variance = e.leg_variance_m2;
  c.euler_variance = Vec3(e.euler_variance_rad2[0], e.euler_variance_rad2[1], e.euler_variance_rad2[2]);
  c.rate_variance = Vec3(e.rate_variance_rad2_s2[0], e.rate_variance_rad2_s2[1], e.rate_variance_rad2_s2[2]);
  for (int i = 0; i < 12; ++i) c.initial_variance(i) = e.initial_variance[i];
  c.gate_legs = e.gate_legs;
  c.gate_euler = e.gate_euler;
  c.gate_rates = e.gate_rates;
  return c;
}

Mat12 process_noise(const EkfConfig& c, double motion_weight) {
  const double dt = c.dt_s;
  Mat12 q = c.process_floor.asDiagonal();
  for (int i = 0; i < 6; ++i) {
    const double sigma = (1.0 - motion_weight) * c.accel_sigma(i) + motion_weight * c.accel_sigma_moving(i);
    const double s2 = sigma * sigma;
    q(i, i) += s2 * dt * dt * dt * dt / 4.0;
    q(i, i + 6) += s2 * dt * dt * dt / 2.0;
    q(i + 6, i) += s2 * dt * dt * dt / 2.0;
    q(i + 6, i + 6) += s2 * dt * dt;
  }
  return q;
}

EstimatorInit Ekf::init(const Vec6& legs_m, const Vec3& euler_rad) {
  if (!legs_m.allFinite() || !euler_rad.allFinite()) return EstimatorInit::invalid_input;
  // Lengths the actuators cannot have are a sensor fault, not a pose to estimate.
  const double lo = cfg_.geometry.leg_min_m - kStrokeTolerance_m;
  const double hi = cfg_.geometry.leg_max_m + kStrokeTolerance_m;
  if ((legs_m.array() < lo).any() || (legs_m.array() > hi).any()) return EstimatorInit::invalid_input;
  const model::FkResult fk = model::forward_kinematics(cfg_.geometry, cfg_.fk, legs_m, cfg_.home_pose);
  if (!fk.converged()) return EstimatorInit::fk_failed;
  Vec12 xi = Vec12::Zero();
  xi.head<6>() = fk.pose;
  start(xi, cfg_.initial_variance.asDiagonal(), model::wrap_angle(euler_rad.z() - fk.pose(idx::kYaw)), Vec3::Zero(),
        true);
  return EstimatorInit::ok;
}

void Ekf::predict(const Vec6& accel_cmd) {
  if (!initialised_ || fault_) return;
  Vec6 u = accel_cmd;
  if (!u.allFinite()) {
    ++rejected_inputs_;
    u.setZero();  // predict as a free double integrator rather than not at all
  }
  const double dt = cfg_.dt_s;
  xi_.head<6>() += dt * xi_.tail<6>();
  xi_.tail<6>() += dt * u;
  // A_d P A_d^T with A_d = [I dt I; 0 I], by blocks: 6x6 products only.
  const model::Mat6 p12 = p_.topRightCorner<6, 6>() + dt * p_.bottomRightCorner<6, 6>();
  p_.topLeftCorner<6, 6>() +=
      dt * (p_.topRightCorner<6, 6>() + p_.bottomLeftCorner<6, 6>()) + dt * dt * p_.bottomRightCorner<6, 6>();
  p_.topRightCorner<6, 6>() = p12;
  p_.bottomLeftCorner<6, 6>() = p12.transpose();
  // The leg speeds the estimate implies (the Jacobian is zero before the first legs update:
  // at rest). A non-finite rate would make the weight NaN: check_health latches it anyway.
  double w = 0.0;
  if (cfg_.moving_leg_speed_m_s > 0.0) {
    const double fastest = (leg_jacobian_ * xi_.tail<6>()).cwiseAbs().maxCoeff();
    w = fastest >= cfg_.moving_leg_speed_m_s ? 1.0 : fastest / cfg_.moving_leg_speed_m_s;
  }
  motion_weight_ = w;
  p_ += process_noise(cfg_, w);
  check_health();
}

template <int M>
void Ekf::update_block(const Eigen::Matrix<double, M, 1>& innovation, const Eigen::Matrix<double, M, 12>& h,
                       const Eigen::Matrix<double, M, M>& r, double gate, BlockCounters& counters) {
  const Eigen::Matrix<double, 12, M> ph = p_ * h.transpose();
  const Eigen::Matrix<double, M, M> s = h * ph + r;
  const model::SpdSolver<M> s_spd(s);
  if (!s_spd.ok()) {
    fault_ = true;  // S = H P H^T + R not positive definite: P is broken
    return;
  }
  const double nis = innovation.dot(s_spd.solve(innovation));
  counters.last_nis = nis;
  if (!(nis <= gate)) {
    ++counters.gated;
    return;
  }
  const Eigen::Matrix<double, 12, M> k =
      s_spd.solve(Eigen::Matrix<double, M, 12>(ph.transpose())).transpose();  // P H^T S^-1
  xi_ += k * innovation;
  const Mat12 ikh = Mat12::Identity() - k * h;
  p_ = ikh * p_ * ikh.transpose() + k * r * k.transpose();
  p_ = 0.5 * (p_ + p_.transpose());
  for (int a = idx::kRoll; a <= idx::kYaw; ++a) xi_(a) = model::wrap_angle(xi_(a));
  ++counters.updates;
}

void Ekf::update(const Measurements& z) {
  if (!initialised_ || fault_) return;
  if (!z.has_legs) {
    ++legs_.absent;
  } else if (!z.legs_m.allFinite()) {
    ++legs_.non_finite;
  } else {
    model::Legs legs;
    model::inverse_kinematics(cfg_.geometry, xi_.head<6>(), legs);
    Eigen::Matrix<double, 6, 12> h;
    leg_jacobian_ = model::leg_pose_jacobian(legs, xi_.segment<3>(idx::kRoll));
    h.leftCols<6>() = leg_jacobian_;
    // The second-order term (d(J qdot)/dq tau) is left out: at the platform's rates it is
    // below a micron.
    h.rightCols<6>() = -cfg_.leg_delay_s * leg_jacobian_;
    const Vec6 predicted = legs.length_m - cfg_.leg_delay_s * (leg_jacobian_ * xi_.tail<6>());
    const model::Mat6 rl = model::Mat6::Identity() * cfg_.leg_variance;
    const std::uint32_t gated_before = legs_.gated;
    update_block<6>(z.legs_m - predicted, h, rl, cfg_.gate_legs, legs_);
    legs_gated_in_a_row_ = legs_.gated != gated_before ? legs_gated_in_a_row_ + 1 : 0;
    // The legs are the absolute reference of the pose: if they disagree with the estimate
    // for long, the estimate is what is wrong (an upset, a bad start). Re-anchor the pose
    // on forward kinematics of the measured legs and reopen the covariance.
    if (legs_gated_in_a_row_ >= kReanchorAfterGated) reanchor(z.legs_m);
  }

  if (!z.has_euler) {
    ++euler_.absent;
  } else if (!z.euler_rad.allFinite()) {
    ++euler_.non_finite;
  } else {
    const Vec3 rr = xi_.segment<3>(idx::kRoll);
    Vec3 innov = z.euler_rad - rr;
    innov.z() -= yaw_offset_;
    for (int k = 0; k < 3; ++k) innov(k) = model::wrap_angle(innov(k));
    if (learning_imu_offsets()) {
      // Average the offset while the legs alone carry yaw; fuse roll and pitch only.
      yaw_learn_sum_ += innov.z();
      yaw_learn_variance_ += cfg_.euler_variance.z() + p_(idx::kYaw, idx::kYaw);
      ++yaw_learn_count_;
      if (!learning_imu_offsets()) finish_learning();
      Eigen::Matrix<double, 2, 12> h = Eigen::Matrix<double, 2, 12>::Zero();
      h(0, idx::kRoll) = 1.0;
      h(1, idx::kPitch) = 1.0;
      const Eigen::Matrix<double, 2, 2> r2 = cfg_.euler_variance.head<2>().asDiagonal().toDenseMatrix();
      // The 3-dof gate (16.3) on 2 dof is wider than their own 99.9 % quantile (13.8):
      // conservative while the offset is being learned.
      update_block<2>(innov.head<2>(), h, r2, cfg_.gate_euler, euler_);
    } else {
      Eigen::Matrix<double, 3, 12> h = Eigen::Matrix<double, 3, 12>::Zero();
      h.block<3, 3>(0, idx::kRoll).setIdentity();
      Vec3 var = cfg_.euler_variance;
      var.z() += yaw_offset_variance_;
      update_block<3>(innov, h, var.asDiagonal().toDenseMatrix(), cfg_.gate_euler, euler_);
    }
  }

  if (!z.has_rates) {
    ++rates_.absent;
  } else if (!z.body_rate_rad_s.allFinite()) {
    ++rates_.non_finite;
  } else {
    const Vec3 rr = xi_.segment<3>(idx::kRoll);
    const Vec3 rrdot = xi_.segment<3>(idx::kRate + idx::kRoll);
    Eigen::Matrix<double, 3, 12> h = Eigen::Matrix<double, 3, 12>::Zero();
    for (int k = 0; k < 3; ++k) {
      h.col(idx::kRoll + k) = model::euler_to_omega_platform_partial(rr, k) * rrdot;
    }
    h.block<3, 3>(0, idx::kRate + idx::kRoll) = model::euler_to_omega_platform(rr);
    const Vec3 innov = z.body_rate_rad_s - rate_bias_ - model::euler_to_omega_platform(rr) * rrdot;
    // The mean of several frames has their noise over their number (a count below 1 is 1).
    const Vec3 rate_variance = cfg_.rate_variance / (z.rate_frames > 1 ? static_cast<double>(z.rate_frames) : 1.0);
    if (learning_imu_offsets()) {
      // The platform rests while the offsets are learned (the drives are off in INIT), so
      // the measured rate is bias plus noise. Against the estimate instead, the estimate's
      // own slow leg-noise wander would be learned with it (~0.5 mrad/s on the ODE plant).
      rate_window_.add(z.body_rate_rad_s, rate_variance);
    } else {
      const Vec3 var = rate_variance + rate_bias_variance_;
      update_block<3>(innov, h, var.asDiagonal().toDenseMatrix(), cfg_.gate_rates, rates_);
    }
  }
  check_health();
}

void Ekf::finish_learning() {
  const double n = static_cast<double>(kLearnSteps);
  yaw_offset_ = model::wrap_angle(yaw_offset_ + yaw_learn_sum_ / n);
  yaw_offset_variance_ = yaw_learn_variance_ / (n * n);
  // Rate samples may have been missing (an IMU sending Euler frames only): no bias then.
  rate_window_.close(rate_bias_, rate_bias_variance_);
}

double Ekf::rate_noise_ratio() const { return learning_imu_offsets() ? 0.0 : rate_window_.noise_ratio(); }

void Ekf::reanchor(const Vec6& legs_m) {
  legs_gated_in_a_row_ = 0;
  const model::FkResult fk = model::forward_kinematics(cfg_.geometry, cfg_.fk, legs_m, xi_.head<6>());
  if (!fk.converged()) return;
  xi_.head<6>() = fk.pose;
  // The rates are reopened too: an estimate that drifted off the legs usually did so on a
  // wrong rate, which a confident rate covariance would keep (every later legs update then
  // gated again; seen with a small process noise and a start 2 sigma off in z rate).
  p_ = cfg_.initial_variance.asDiagonal();
  ++reanchors_;
}

void Ekf::init_state(const Vec12& xi, const Mat12& p, double yaw_offset_rad, const Vec3& rate_bias_rad_s) {
  start(xi, 0.5 * (p + p.transpose()), yaw_offset_rad, rate_bias_rad_s, false);
  check_health();
}

void Ekf::start(const Vec12& xi, const Mat12& p, double yaw_offset_rad, const Vec3& rate_bias_rad_s,
                bool learn_offsets) {
  xi_ = xi;
  p_ = p;
  yaw_offset_ = yaw_offset_rad;
  yaw_learn_count_ = learn_offsets ? 0 : kLearnSteps;
  yaw_learn_sum_ = 0.0;
  yaw_learn_variance_ = 0.0;
  yaw_offset_variance_ = 0.0;
  rate_bias_ = rate_bias_rad_s;
  rate_window_.clear();
  rate_bias_variance_.setZero();
  legs_ = euler_ = rates_ = BlockCounters{};
  legs_gated_in_a_row_ = 0;
  leg_jacobian_.setZero();
  motion_weight_ = 0.0;
  initialised_ = true;
  fault_ = false;
}

void Ekf::check_health() {
  if (!xi_.allFinite() || !p_.allFinite()) {
    fault_ = true;
    return;
  }
  if (!model::positive_definite<12>(p_)) fault_ = true;
}

}  // namespace stewart::estimation
