#include "params/param_table.hpp"

#include <cstring>

namespace stewart::params {
namespace {

// Accessors, one per field (per channel or axis by template), so that the table stays a
// constant array of plain rows.
template <int I>
double get_retracted(const RuntimeParams& r) {
  return r.fast.adc_code_retracted[I];
}
template <int I>
void set_retracted(RuntimeParams& r, double v) {
  r.fast.adc_code_retracted[I] = static_cast<int>(v);
}
template <int I>
double get_extended(const RuntimeParams& r) {
  return r.fast.adc_code_extended[I];
}
template <int I>
void set_extended(RuntimeParams& r, double v) {
  r.fast.adc_code_extended[I] = static_cast<int>(v);
}
template <int I>
double get_accel_sigma(const RuntimeParams& r) {
  return r.estimation.process_accel_sigma[I];
}
template <int I>
void set_accel_sigma(RuntimeParams& r, double v) {
  r.estimation.process_accel_sigma[I] = v;
}
template <int I>
double get_accel_sigma_moving(const RuntimeParams& r) {
  return r.estimation.process_accel_sigma_moving[I];
}
template <int I>
void set_accel_sigma_moving(RuntimeParams& r, double v) {
  r.estimation.process_accel_sigma_moving[I] = v;
}
template <int I>
double get_euler_variance(const RuntimeParams& r) {
  return r.estimation.euler_variance_rad2[I];
}
template <int I>
void set_euler_variance(RuntimeParams& r, double v) {
  r.estimation.euler_variance_rad2[I] = v;
}
template <int I>
double get_rate_variance(const RuntimeParams& r) {
  return r.estimation.rate_variance_rad2_s2[I];
}
template <int I>
void set_rate_variance(RuntimeParams& r, double v) {
  r.estimation.rate_variance_rad2_s2[I] = v;
}

#define STEWART_FIELD(path)                                                     \
  [](const RuntimeParams& r) -> double { return static_cast<double>(r.path); }, \
      [](RuntimeParams& r, double v) { r.path = static_cast<decltype(r.path)>(v); }

// A code must stay strictly inside the open-pot thresholds (adc_open_low_code,
// adc_open_high_code) to be a valid reading at all.
constexpr double kCodeMin = kFastLoop.adc_open_low_code + 1;
constexpr double kCodeMax = kFastLoop.adc_open_high_code - 1;
constexpr const char* kRetracted = "ADC code with the leg fully retracted (calibration)";
constexpr const char* kExtended = "ADC code with the leg fully extended (calibration)";
constexpr const char* kSigma = "EKF process noise: unmodelled acceleration sigma at rest";
constexpr const char* kSigmaMoving = "EKF process noise: acceleration sigma with the legs moving";
// The frames' ranges: the work frame anywhere within a metre of the base's origin, the tool
// and the pivot within half a metre of the platform's (beyond either the platform cannot
// reach a pose that uses them), the angles a half-turn either way.
constexpr double kPiParam = model::kPi;
constexpr const char* kWorkPosition = "work frame's origin in the base frame";
constexpr const char* kWorkAngle = "work frame's roll, pitch, yaw in the base frame (Rz Ry Rx)";
constexpr const char* kToolPosition = "tool frame's origin in the platform frame";
constexpr const char* kToolAngle = "tool frame's roll, pitch, yaw in the platform frame (Rz Ry Rx)";
constexpr const char* kPivot = "pivot point about which user rotations turn, in the platform frame";

}  // namespace

RuntimeParams default_runtime_params(const Profile& profile) noexcept {
  RuntimeParams v{kFastLoop,
                  profile.estimation,
                  kLinkLossTimeoutMs,
                  kOffboardMaxAgeMs,
                  kOffboardTimeoutMs,
                  control::ControllerParams{},
                  estimation::EstimatorParams{},
                  model::FrameParams{}};
  // FL-LQR's weights are the profile's (the paper's profile has its own).
  set_lqr_weights(v.controllers.fl_lqr, profile.control.state_weight, profile.control.input_weight);
  return v;
}

// Ids are the link's: rows may be added, never renumbered.
const ParamInfo kParamTable[] = {
    {0, "adc_code_retracted_0", ParamType::integer, "code", kCodeMin, kCodeMax, kNotRunning, kRetracted,
     get_retracted<0>, set_retracted<0>},
    {1, "adc_code_retracted_1", ParamType::integer, "code", kCodeMin, kCodeMax, kNotRunning, kRetracted,
     get_retracted<1>, set_retracted<1>},
    {2, "adc_code_retracted_2", ParamType::integer, "code", kCodeMin, kCodeMax, kNotRunning, kRetracted,
     get_retracted<2>, set_retracted<2>},
    {3, "adc_code_retracted_3", ParamType::integer, "code", kCodeMin, kCodeMax, kNotRunning, kRetracted,
     get_retracted<3>, set_retracted<3>},
    {4, "adc_code_retracted_4", ParamType::integer, "code", kCodeMin, kCodeMax, kNotRunning, kRetracted,
     get_retracted<4>, set_retracted<4>},
    {5, "adc_code_retracted_5", ParamType::integer, "code", kCodeMin, kCodeMax, kNotRunning, kRetracted,
     get_retracted<5>, set_retracted<5>},
    {6, "adc_code_extended_0", ParamType::integer, "code", kCodeMin, kCodeMax, kNotRunning, kExtended, get_extended<0>,
     set_extended<0>},
    {7, "adc_code_extended_1", ParamType::integer, "code", kCodeMin, kCodeMax, kNotRunning, kExtended, get_extended<1>,
     set_extended<1>},
    {8, "adc_code_extended_2", ParamType::integer, "code", kCodeMin, kCodeMax, kNotRunning, kExtended, get_extended<2>,
     set_extended<2>},
    {9, "adc_code_extended_3", ParamType::integer, "code", kCodeMin, kCodeMax, kNotRunning, kExtended, get_extended<3>,
     set_extended<3>},
    {10, "adc_code_extended_4", ParamType::integer, "code", kCodeMin, kCodeMax, kNotRunning, kExtended, get_extended<4>,
     set_extended<4>},
    {11, "adc_code_extended_5", ParamType::integer, "code", kCodeMin, kCodeMax, kNotRunning, kExtended, get_extended<5>,
     set_extended<5>},
    {20, "position_filter_hz", ParamType::real, "Hz", 1.0, 200.0, kNotRunning,
     "cut-off of the fast loop's low-pass on the calibrated stroke", STEWART_FIELD(fast.position_filter_hz)},
    {21, "velocity_filter_hz", ParamType::real, "Hz", 1.0, 200.0, kNotRunning,
     "cut-off of the low-pass on the differentiated position", STEWART_FIELD(fast.velocity_filter_hz)},
    {22, "kp_duty_per_m", ParamType::real, "1/m", 0.0, 2047.0, kNotRunning,
     "proportional gain of the leg position loop", STEWART_FIELD(fast.kp_duty_per_m)},
    {23, "ki_duty_per_m_s", ParamType::real, "1/(m s)", 0.0, 15000.0, kNotRunning,
     "integral gain of the leg position loop", STEWART_FIELD(fast.ki_duty_per_m_s)},
    {24, "kv_duty_per_m_s", ParamType::real, "s/m", 0.0, 255.0, kCompiledIn,
     "gain on the slow loop's leg rate less the filtered leg rate", STEWART_FIELD(fast.kv_duty_per_m_s)},
    {25, "duty_limit", ParamType::real, "1", 0.05, 0.99, kCompiledIn, "largest |duty| the fast loop commands",
     STEWART_FIELD(fast.duty_limit)},
    {26, "duty_slew_per_s", ParamType::real, "1/s", 1.0, 1000.0, kCompiledIn, "largest change of duty per second",
     STEWART_FIELD(fast.duty_slew_per_s)},
    {30, "soft_limit_margin_m", ParamType::real, "m", 0.0, 0.05, kNotRunning,
     "no push outwards within this of either end of the stroke", STEWART_FIELD(fast.soft_limit_margin_m)},
    {31, "tracking_error_limit_m", ParamType::real, "m", 0.001, 0.1, kNotRunning,
     "a leg further than this from its reference ...", STEWART_FIELD(fast.tracking_error_limit_m)},
    {32, "tracking_error_ticks", ParamType::integer, "tick", 10.0, 5000.0, kNotRunning,
     "... for this many ticks in a row raises tracking (also the stall time)",
     STEWART_FIELD(fast.tracking_error_ticks)},
    {33, "stall_duty", ParamType::real, "1", 0.05, 0.99, kNotRunning,
     "a push at least this strong towards the reference ...", STEWART_FIELD(fast.stall_duty)},
    {34, "stall_travel_m", ParamType::real, "m", 0.0001, 0.02, kNotRunning,
     "... that moves the leg less than this in tracking_error_ticks is a stall", STEWART_FIELD(fast.stall_travel_m)},
    {40, "ekf_leg_variance_m2", ParamType::real, "m^2", 1e-12, 100.0, kNotRunning,
     "EKF measurement noise of each leg length", STEWART_FIELD(estimation.leg_variance_m2)},
    {41, "ekf_euler_variance_roll", ParamType::real, "rad^2", 1e-12, 100.0, kNotRunning,
     "EKF measurement noise of the IMU's roll", get_euler_variance<0>, set_euler_variance<0>},
    {42, "ekf_euler_variance_pitch", ParamType::real, "rad^2", 1e-12, 100.0, kNotRunning,
     "EKF measurement noise of the IMU's pitch", get_euler_variance<1>, set_euler_variance<1>},
    {43, "ekf_euler_variance_yaw", ParamType::real, "rad^2", 1e-12, 100.0, kNotRunning,
     "EKF measurement noise of the IMU's yaw", get_euler_variance<2>, set_euler_variance<2>},
    {44, "ekf_rate_variance_x", ParamType::real, "rad^2/s^2", 1e-12, 100.0, kNotRunning,
     "EKF measurement noise of the gyro's x rate", get_rate_variance<0>, set_rate_variance<0>},
    {45, "ekf_rate_variance_y", ParamType::real, "rad^2/s^2", 1e-12, 100.0, kNotRunning,
     "EKF measurement noise of the gyro's y rate", get_rate_variance<1>, set_rate_variance<1>},
    {46, "ekf_rate_variance_z", ParamType::real, "rad^2/s^2", 1e-12, 100.0, kNotRunning,
     "EKF measurement noise of the gyro's z rate", get_rate_variance<2>, set_rate_variance<2>},
    {50, "ekf_accel_sigma_x", ParamType::real, "m/s^2", 0.0, 100.0, kNotRunning, kSigma, get_accel_sigma<0>,
     set_accel_sigma<0>},
    {51, "ekf_accel_sigma_y", ParamType::real, "m/s^2", 0.0, 100.0, kNotRunning, kSigma, get_accel_sigma<1>,
     set_accel_sigma<1>},
    {52, "ekf_accel_sigma_z", ParamType::real, "m/s^2", 0.0, 100.0, kNotRunning, kSigma, get_accel_sigma<2>,
     set_accel_sigma<2>},
    {53, "ekf_accel_sigma_roll", ParamType::real, "rad/s^2", 0.0, 1000.0, kNotRunning, kSigma, get_accel_sigma<3>,
     set_accel_sigma<3>},
    {54, "ekf_accel_sigma_pitch", ParamType::real, "rad/s^2", 0.0, 1000.0, kNotRunning, kSigma, get_accel_sigma<4>,
     set_accel_sigma<4>},
    {55, "ekf_accel_sigma_yaw", ParamType::real, "rad/s^2", 0.0, 1000.0, kNotRunning, kSigma, get_accel_sigma<5>,
     set_accel_sigma<5>},
    {56, "ekf_accel_sigma_moving_x", ParamType::real, "m/s^2", 0.0, 100.0, kNotRunning, kSigmaMoving,
     get_accel_sigma_moving<0>, set_accel_sigma_moving<0>},
    {57, "ekf_accel_sigma_moving_y", ParamType::real, "m/s^2", 0.0, 100.0, kNotRunning, kSigmaMoving,
     get_accel_sigma_moving<1>, set_accel_sigma_moving<1>},
    {58, "ekf_accel_sigma_moving_z", ParamType::real, "m/s^2", 0.0, 100.0, kNotRunning, kSigmaMoving,
     get_accel_sigma_moving<2>, set_accel_sigma_moving<2>},
    {59, "ekf_accel_sigma_moving_roll", ParamType::real, "rad/s^2", 0.0, 1000.0, kNotRunning, kSigmaMoving,
     get_accel_sigma_moving<3>, set_accel_sigma_moving<3>},
    {60, "ekf_accel_sigma_moving_pitch", ParamType::real, "rad/s^2", 0.0, 1000.0, kNotRunning, kSigmaMoving,
     get_accel_sigma_moving<4>, set_accel_sigma_moving<4>},
    {61, "ekf_accel_sigma_moving_yaw", ParamType::real, "rad/s^2", 0.0, 1000.0, kNotRunning, kSigmaMoving,
     get_accel_sigma_moving<5>, set_accel_sigma_moving<5>},
    {62, "ekf_moving_leg_speed_m_s", ParamType::real, "m/s", 0.0, 0.1, kNotRunning,
     "leg speed at which the EKF's process noise reaches its moving value",
     STEWART_FIELD(estimation.moving_leg_speed_m_s)},
    {70, "link_loss_timeout_ms", ParamType::integer, "ms", 100.0, 5000.0, kAnyMode,
     "running without a valid heartbeat for this long: hold, ramp down, disarm", STEWART_FIELD(link_loss_timeout_ms)},
    {71, "offboard_max_age_ms", ParamType::integer, "ms", 5.0, 1000.0, kAnyMode,
     "an offboard setpoint for a telemetry frame older than this is refused (late)",
     STEWART_FIELD(offboard_max_age_ms)},
    {72, "offboard_timeout_ms", ParamType::integer, "ms", 20.0, 2000.0, kAnyMode,
     "offboard control without a setpoint for this long: a soft stop, then a hold", STEWART_FIELD(offboard_timeout_ms)},
    // The frames every user pose is in (model/frames.hpp, docs/frames.md), changeable when not
    // running: a change while moving would move the platform.
    {80, "work_x_m", ParamType::real, "m", -1.0, 1.0, kNotRunning, kWorkPosition, STEWART_FIELD(frames.work_m[0])},
    {81, "work_y_m", ParamType::real, "m", -1.0, 1.0, kNotRunning, kWorkPosition, STEWART_FIELD(frames.work_m[1])},
    {82, "work_z_m", ParamType::real, "m", -1.0, 1.0, kNotRunning, kWorkPosition, STEWART_FIELD(frames.work_m[2])},
    {83, "work_roll_rad", ParamType::real, "rad", -kPiParam, kPiParam, kNotRunning, kWorkAngle,
     STEWART_FIELD(frames.work_rad[0])},
    {84, "work_pitch_rad", ParamType::real, "rad", -kPiParam, kPiParam, kNotRunning, kWorkAngle,
     STEWART_FIELD(frames.work_rad[1])},
    {85, "work_yaw_rad", ParamType::real, "rad", -kPiParam, kPiParam, kNotRunning, kWorkAngle,
     STEWART_FIELD(frames.work_rad[2])},
    {86, "tool_x_m", ParamType::real, "m", -0.5, 0.5, kNotRunning, kToolPosition, STEWART_FIELD(frames.tool_m[0])},
    {87, "tool_y_m", ParamType::real, "m", -0.5, 0.5, kNotRunning, kToolPosition, STEWART_FIELD(frames.tool_m[1])},
    {88, "tool_z_m", ParamType::real, "m", -0.5, 0.5, kNotRunning, kToolPosition, STEWART_FIELD(frames.tool_m[2])},
    {89, "tool_roll_rad", ParamType::real, "rad", -kPiParam, kPiParam, kNotRunning, kToolAngle,
     STEWART_FIELD(frames.tool_rad[0])},
    {90, "tool_pitch_rad", ParamType::real, "rad", -kPiParam, kPiParam, kNotRunning, kToolAngle,
     STEWART_FIELD(frames.tool_rad[1])},
    {91, "tool_yaw_rad", ParamType::real, "rad", -kPiParam, kPiParam, kNotRunning, kToolAngle,
     STEWART_FIELD(frames.tool_rad[2])},
    {92, "pivot_x_m", ParamType::real, "m", -0.5, 0.5, kNotRunning, kPivot, STEWART_FIELD(frames.pivot_m[0])},
    {93, "pivot_y_m", ParamType::real, "m", -0.5, 0.5, kNotRunning, kPivot, STEWART_FIELD(frames.pivot_m[1])},
    {94, "pivot_z_m", ParamType::real, "m", -0.5, 0.5, kNotRunning, kPivot, STEWART_FIELD(frames.pivot_m[2])},
// Every controller's parameters, from its list (params/controllers/), changeable in IDLE.
#define STEWART_CONTROLLER_PARAM_ROW(controller, index, field, name, unit, min, max, value, meaning) \
  {control::controller_param_id(control::ControllerId::controller, index),                           \
   name,                                                                                             \
   ParamType::real,                                                                                  \
   unit,                                                                                             \
   min,                                                                                              \
   max,                                                                                              \
   kNotRunning,                                                                                      \
   meaning,                                                                                          \
   STEWART_FIELD(controllers.controller.field)},
#define STEWART_CONTROLLER_PARAM_ROWS(id, member, Class, name, about, param_list) \
  param_list(STEWART_CONTROLLER_PARAM_ROW)
    STEWART_CONTROLLERS(STEWART_CONTROLLER_PARAM_ROWS)
#undef STEWART_CONTROLLER_PARAM_ROWS
#undef STEWART_CONTROLLER_PARAM_ROW
// Every estimator's parameters, from its list (params/estimators/), changeable when not
// running: the selected estimator takes them at once, its state kept.
#define STEWART_ESTIMATOR_PARAM_ROW(estimator, index, field, name, unit, min, max, value, meaning) \
  {estimation::estimator_param_id(estimation::EstimatorId::estimator, index),                      \
   name,                                                                                           \
   ParamType::real,                                                                                \
   unit,                                                                                           \
   min,                                                                                            \
   max,                                                                                            \
   kNotRunning,                                                                                    \
   meaning,                                                                                        \
   STEWART_FIELD(estimators.estimator.field)},
#define STEWART_ESTIMATOR_PARAM_ROWS(id, member, Class, name, about, param_list) param_list(STEWART_ESTIMATOR_PARAM_ROW)
        STEWART_ESTIMATORS(STEWART_ESTIMATOR_PARAM_ROWS)
#undef STEWART_ESTIMATOR_PARAM_ROWS
#undef STEWART_ESTIMATOR_PARAM_ROW
};
const std::size_t kParamCount = sizeof kParamTable / sizeof kParamTable[0];
static_assert(sizeof kParamTable / sizeof kParamTable[0] == kParamRowCount,
              "kFixedParamCount (param_table.hpp) is not the number of fixed rows");

#undef STEWART_FIELD

const ParamInfo* find_param(std::uint16_t id) noexcept {
  for (std::size_t i = 0; i < kParamCount; ++i) {
    if (kParamTable[i].id == id) return &kParamTable[i];
  }
  return nullptr;
}

const ParamInfo* find_param(const char* name) noexcept {
  if (name == nullptr) return nullptr;
  for (std::size_t i = 0; i < kParamCount; ++i) {
    if (std::strcmp(kParamTable[i].name, name) == 0) return &kParamTable[i];
  }
  return nullptr;
}

}  // namespace stewart::params
