// FL-LQR's weights (control/controllers/fl_lqr_controller.hpp), one row each:
// X(controller, index, field, "name", "unit", min, max, default, "meaning"), as
// params/controllers/pid.hpp describes. They are the diagonals of the LQR's weights on the
// feedback-linearised double integrator (control/lqr.hpp): N over the pose error and its
// rate, O over the virtual input, an acceleration. Only N / O matters; with O in units of 1,
// N's pose weights are in 1/s^4 and its rate weights in 1/s^2.
//
// Their defaults are the profile's (params/profile.hpp, Control): the default profile's
// come from the arrays below, which profiles.cpp builds that profile from; the paper's
// profile has the paper's. A set takes effect once the controller has designed its new
// gain, an axis per slow step, while not running (the firmware refuses to arm on it before).
//
// The ranges keep the design well posed: every weight positive (N > 0 makes the loop
// detectable, O > 0 the problem regular), and N / O within 1e-8 .. 1e8, over which an
// axis's DARE and CARE converge in at most 40 iterations (tests/control/lqr_test.cpp tries
// the corners).
#pragma once

namespace stewart::params {

// The default profile's N and O. The rate weights are about a fifth of the pose's: damped
// enough that the step's last step (150 mrad of pitch and yaw at once) settles into the
// hold in ~4 s with 2 kg 5 cm off centre too (at half these it overshot 4.9 mrad and held
// only after ~5 s). The pose weights and O are the paper's (section V-A).
inline constexpr double kLqrPoseWeight[6] = {30, 30, 5, 30, 30, 200};
inline constexpr double kLqrRateWeight[6] = {6, 6, 2, 6, 6, 40};
inline constexpr double kLqrInputWeight[6] = {10, 10, 10, 10, 10, 10};

inline constexpr double kLqrWeightMin = 1e-4;
inline constexpr double kLqrWeightMax = 1e4;

}  // namespace stewart::params

#define STEWART_LQR_POSE_WEIGHT(X, i, axis)                                                                           \
  X(fl_lqr, i, q_##axis, "lqr_q_" #axis, "1/s^4", ::stewart::params::kLqrWeightMin, ::stewart::params::kLqrWeightMax, \
    ::stewart::params::kLqrPoseWeight[i], "FL-LQR: N's weight on the " #axis " error")
#define STEWART_LQR_RATE_WEIGHT(X, i, axis)                                                         \
  X(fl_lqr, 6 + (i), q_rate_##axis, "lqr_q_rate_" #axis, "1/s^2", ::stewart::params::kLqrWeightMin, \
    ::stewart::params::kLqrWeightMax, ::stewart::params::kLqrRateWeight[i],                         \
    "FL-LQR: N's weight on the " #axis " rate error")
#define STEWART_LQR_INPUT_WEIGHT(X, i, axis)                                           \
  X(fl_lqr, 12 + (i), r_##axis, "lqr_r_" #axis, "1", ::stewart::params::kLqrWeightMin, \
    ::stewart::params::kLqrWeightMax, ::stewart::params::kLqrInputWeight[i],           \
    "FL-LQR: O's weight on the " #axis " acceleration")
#define STEWART_LQR_AXES(X, W) W(X, 0, x) W(X, 1, y) W(X, 2, z) W(X, 3, roll) W(X, 4, pitch) W(X, 5, yaw)

#define STEWART_FL_LQR_PARAMS(X)               \
  STEWART_LQR_AXES(X, STEWART_LQR_POSE_WEIGHT) \
  STEWART_LQR_AXES(X, STEWART_LQR_RATE_WEIGHT) \
  STEWART_LQR_AXES(X, STEWART_LQR_INPUT_WEIGHT)

namespace stewart::params {

// The rows' fields (of the controller's parameters, control::ControllerParams::fl_lqr) as
// the arrays the LQR design takes, N's diagonal over [pose, rate] and O's, and back: the
// rows' indices are the arrays' places.
template <class P>
void lqr_weights(const P& p, double (&state)[12], double (&input)[6]) noexcept {
#define STEWART_LQR_GET(plugin, index, field, name, unit, min, max, value, meaning) \
  if ((index) < 12) {                                                               \
    state[(index) % 12] = p.field;                                                  \
  } else {                                                                          \
    input[((index)-12) % 6] = p.field;                                              \
  }
  STEWART_FL_LQR_PARAMS(STEWART_LQR_GET)
#undef STEWART_LQR_GET
}
template <class P>
void set_lqr_weights(P& p, const double (&state)[12], const double (&input)[6]) noexcept {
#define STEWART_LQR_SET(plugin, index, field, name, unit, min, max, value, meaning) \
  p.field = (index) < 12 ? state[(index) % 12] : input[((index)-12) % 6];
  STEWART_FL_LQR_PARAMS(STEWART_LQR_SET)
#undef STEWART_LQR_SET
}

}  // namespace stewart::params
