// Vehicle motion cues: the classical washout filter of motion simulators (Reid and Nahon's
// classical algorithm), specific force and angular rate of a vehicle in, platform pose out.
//
// The vehicle frame is x forward, y left, z up. The specific force is f = a - g, so at rest
// f = (0, 0, +9.81) m/s^2; the angular rates are about those axes, rad/s. The channels:
//   translation  each axis' specific force, less gravity's at rest, scaled (scale_translation), is
//                high-passed (a first order at translation_break_hz), then driven through the
//                washout x'' + 2 zeta w x' + w^2 x = a at translation_washout_hz. A sustained
//                acceleration moves the platform and then brings it back, at the rate the
//                second order returns.
//   tilt         what the high-pass took from the surge and sway force, low-passed (a second
//                order at tilt_hz), is shown as a tilt: gravity along the tilted platform is
//                the sustained acceleration (tilt coordination), pitch = asin(fx / g),
//                roll = -asin(fy / g). The tilt is rate-limited (tilt_rate_deg_s) so that the
//                rotation itself stays below what the inner ear notices.
//   rotation     the angular rates, scaled (scale_rotation), high-passed (a second order at
//                rotation_washout_hz), integrated to roll, pitch and yaw.
// The pose is the tilt and the rotation together about the motion's centre. Then, as for
// every motion source, the whole motion is scaled down until every point passes the
// firmware's check of a stream point with its margin (the scale is reported).
#pragma once

#include <string>
#include <vector>

#include "motion/motion_plan.hpp"
#include "params/profile.hpp"

namespace stewart::motion {

struct VehicleSample {
  double specific_force_m_s2[3];  // x forward, y left, z up
  double rate_rad_s[3];           // about x, y, z
};

struct VehicleRecord {
  double dt_s = 0.0;
  std::vector<VehicleSample> samples;
};

// CSV: a header naming t, fx, fy, fz (m/s^2) and wx, wy, wz (rad/s), in any order ('#'
// lines skipped); time uniform to 0.1 % of the step; at least 16 rows. False with `error`
// naming the line otherwise.
bool parse_vehicle_record(const std::string& text, VehicleRecord& out, std::string& error);
bool load_vehicle_record(const std::string& path, VehicleRecord& out, std::string& error);

struct WashoutParams {
  double scale_translation = 0.5;  // of the specific force the platform's surge, sway, heave get
  double scale_rotation = 0.5;     // of the angular rates
  double translation_break_hz = 0.1;
  double translation_washout_hz = 0.4;
  double translation_damping = 1.0;
  double tilt_hz = 0.3;
  double tilt_damping = 1.0;
  double tilt_rate_deg_s = 3.0;  // the tilt's largest rate (3 deg/s: below the vestibular threshold)
  double tilt_max_deg = 10.0;
  double tilt_accel_deg_s2 = 6.0;  // the tilt rate's largest change: smooth enough to be followed
  double rotation_washout_hz = 0.1;
  double rotation_damping = 1.0;
  double gravity_m_s2 = 9.81;
  double margin = 0.2;  // of the workspace and the leg speed kept spare
  double rest_s = 2.0;  // at rest before and after
};

// The parameters by name: the Python client's keyword (the field's own name), stewartctl's
// option, and what it is. Both tools take them from this table.
struct WashoutField {
  const char* name;
  const char* option;
  double WashoutParams::*value;
  const char* meaning;
};
inline constexpr int kWashoutFieldCount = 15;
extern const WashoutField kWashoutFields[kWashoutFieldCount];
// The field named `name`, or nullptr.
const WashoutField* find_washout_field(const std::string& name);

// False with `error` when a value is outside its sense (a scale 0..1, frequencies positive
// and below the record's Nyquist frequency, dampings 0.1..3, a tilt rate 0..20 deg/s, a
// largest tilt 0..30 deg, a tilt acceleration 0..100 deg/s^2, a margin 0..1).
bool check_washout(const WashoutParams& w, double dt_s, std::string& error);

// The vehicle standing: gravity's specific force alone.
inline VehicleSample at_rest(const WashoutParams& w) { return {{0.0, 0.0, w.gravity_m_s2}, {0.0, 0.0, 0.0}}; }

// The filter itself, one sample at a time: what washout() runs over a record, and the live
// cues (motion/live_cues.hpp) over samples as they arrive. Its parameters must pass
// check_washout at dt_s.
class WashoutFilter {
 public:
  WashoutFilter(const WashoutParams& w, double dt_s);
  // The platform's offset from the motion's centre after the vehicle's next sample: surge,
  // sway, heave (m) and roll, pitch, yaw (rad), unscaled.
  model::Vec6 step(const VehicleSample& s);
  double peak_tilt_rate_deg_s() const { return peak_tilt_rate_deg_s_; }

 private:
  // x'' + 2 zeta w x' + w^2 x = w^2 u, integrated semi-implicitly (stable for w dt well below
  // 1; check_washout keeps it below 0.21). Its low-pass is x; its high-pass,
  // s^2 / (s^2 + 2 zeta w s + w^2), is u - x - 2 zeta x' / w.
  struct SecondOrder {
    double w, zeta, x = 0, v = 0;
    double low_pass(double u, double dt);
    double high_pass(double u, double dt);
  };
  // y' = u' - w y.
  struct FirstOrderHighPass {
    double w, last_u = 0, y = 0;
    bool started = false;
    double step(double u, double dt);
  };
  WashoutParams w_;
  double dt_;
  FirstOrderHighPass hp_[3];
  double x_[3] = {0, 0, 0}, v_[3] = {0, 0, 0};  // the translation's washout
  double ww_;
  SecondOrder tilt_lp_[2];
  double tilt_[2] = {0, 0}, tilt_rate_[2] = {0, 0};  // roll, pitch
  SecondOrder rot_hp_[3];
  double angle_[3] = {0, 0, 0};
  double peak_tilt_rate_deg_s_ = 0.0;
};

struct WashoutResult {
  bool ok = false;
  std::string error;
  double scale = 1.0;  // applied to the filter's whole output to fit
  MotionPlan cues;     // the filter's output about the centre, unscaled
  MotionPlan plan;     // scaled, from home up to the centre and back: what is streamed
  PlanCheck check;
  double peak_tilt_rate_deg_s = 0.0;
};

WashoutResult washout(const params::Profile& p, const VehicleRecord& record, const WashoutParams& w);

}  // namespace stewart::motion
