// What the slow step measures for an estimator, and the vocabulary every estimator shares:
// how an init went and what a measurement block did.
#pragma once

#include <cstdint>

#include "model/types.hpp"

namespace stewart::estimation {

struct Measurements {
  model::Vec6 legs_m;
  model::Vec3 euler_rad;        // roll, pitch, yaw as the IMU reports them
  model::Vec3 body_rate_rad_s;  // omega_p: the mean of rate_frames gyro frames
  int rate_frames = 1;          // their number (the rate noise's variance is divided by it)
  bool has_legs = false;
  bool has_euler = false;
  bool has_rates = false;
};

struct BlockCounters {
  std::uint32_t updates = 0;     // accepted
  std::uint32_t gated = 0;       // innovation beyond the gate
  std::uint32_t non_finite = 0;  // measurement rejected for a NaN or infinity
  std::uint32_t absent = 0;      // no measurement this step
  double last_nis = 0.0;         // normalised innovation squared of the last attempt
};

// invalid_input: a non-finite value, or a leg outside the stroke (beyond tolerance).
enum class EstimatorInit { ok, invalid_input, fk_failed };

}  // namespace stewart::estimation
