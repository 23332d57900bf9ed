// The complementary estimator's parameters (estimation/estimators/complementary_estimator.hpp),
// one row each: X(estimator, index, field, "name", "unit", min, max, default, "meaning"), as
// params/controllers/pid.hpp describes for a controller's.
//
// The defaults: an alpha-beta filter on the legs' pose with alpha = 0.1 and beta = 0.00526
// (alpha^2 / (2 - alpha), the critically damped pair: no overshoot after a jump in the
// measurement). Its steady state passes 0.28 of the legs' noise into the pose (0.1 mm legs:
// ~30 um); alpha = 0.5 passed 0.76, and the SIL's hold then began 0.77 mm off where the
// platform stood (seed 1; 2 nm with alpha = 0.1, as with the EKF), at no gain on the step
// (e_t rms 0.0541 both) and 3 % on the sine (0.0274 against 0.0282). The gyro's Euler rates
// are weighted 0.5 against the legs' in the rotation rates, and the IMU's roll and pitch weighted 0.02 against the
// legs' in the measured angles (the legs resolve a tenth of a milliradian, the IMU's angles are good to about a
// milliradian).
#pragma once

#define STEWART_COMPLEMENTARY_PARAMS(X)                                                             \
  X(complementary, 0, pose_gain, "cf_pose_gain", "", 0.001, 1.0, 0.1,                               \
    "complementary: alpha, the share of the legs' pose error taken into the pose each step")        \
  X(complementary, 1, rate_gain, "cf_rate_gain", "", 0.0, 1.0, 0.00526,                             \
    "complementary: beta, the share of the legs' pose error per step taken into the rates")         \
  X(complementary, 2, gyro_weight, "cf_gyro_weight", "", 0.0, 1.0, 0.5,                             \
    "complementary: the gyro's Euler rates' weight in the rotation rates each step (0: legs only)") \
  X(complementary, 3, tilt_weight, "cf_tilt_weight", "", 0.0, 1.0, 0.02,                            \
    "complementary: the IMU's roll and pitch's weight in the measured angles (0: legs only)")       \
  X(complementary, 4, tilt_gate_rad, "cf_tilt_gate_rad", "rad", 0.001, 1.0, 0.05,                   \
    "complementary: IMU angles further than this from the estimate are not blended in (counted gated)")
