// The estimator plug-in point: what an estimator is built from and what the slow step asks of
// it. Every estimator of the table (estimator_table.hpp) is a class with
//
//   explicit E(const EstimatorSetup& s) noexcept;         built for a profile and parameters
//   void configure(const EstimatorSetup& s) noexcept;    new parameters; the state stays
//   EstimatorInit init(const Vec6& legs_m, const Vec3& euler_rad) noexcept;   at rest, in INIT
//   void predict(const Vec6& accel_cmd) noexcept;        the controller's last command
//   void update(const Measurements& z) noexcept;         what this step measured
//   const Vec12& state() const;  const Mat12& covariance() const;   [q; qdot] and its P
//   bool initialised() const;  bool fault() const;
//   bool learning_imu_offsets() const;   still settling: INIT does not end meanwhile
//   double rate_noise_ratio() const;     the gyro's spread against its figure (0: not judged)
//   const Vec3& rate_bias_rad_s() const; the gyro bias it learnt (zero if it learns none)
//   EstimatorHealth health() const;      its counters, for telemetry
//
// The firmware holds one instance of each and runs the selected one only (selected in IDLE,
// which starts INIT again): no heap, no exceptions, every loop bounded. A non-finite state, or
// whatever the estimator judges it cannot recover from, is fault(): the firmware latches
// kFaultEkf and the estimator starts again from init when the fault is cleared.
#pragma once

#include <cstdint>

#include "estimation/estimator_table.hpp"
#include "estimation/measurements.hpp"
#include "model/types.hpp"
#include "params/profile.hpp"

namespace stewart::estimation {

// How far outside the stroke an initial leg length may read (a calibration's error) before
// an init refuses it as a sensor fault.
inline constexpr double kInitStrokeTolerance_m = 0.01;

struct EstimatorSetup {
  const params::Profile& profile;   // geometry, forward kinematics, the slow step's dt_s
  const params::Estimation& noise;  // the sensors' noise figures and gates (the ekf_* parameters)
  // How far behind the pose the measured legs are (fastloop::position_lag_s): the fast
  // loop's position filter delays a leg moving at a constant rate by this much.
  double leg_delay_s;
  const EstimatorParams& params;  // every estimator's own, params.<its member>
};

// Counters telemetry carries (faults.md's gated_* and ekf_reanchors): measurements refused
// per block, and the times the pose was put back on the legs' forward kinematics.
struct EstimatorHealth {
  std::uint32_t gated_legs = 0;
  std::uint32_t gated_euler = 0;
  std::uint32_t gated_rates = 0;
  std::uint32_t reanchors = 0;
};

}  // namespace stewart::estimation
