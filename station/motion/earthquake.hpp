// Earthquake and vibration records on the platform: a ground acceleration time series (the
// common CSV form: a time column and one or more acceleration columns, in g or m/s^2) made
// into a motion along one axis that fits the stroke.
//
// The record's drift is removed: its mean and trend first (the baseline), then everything
// below a high-pass, and the motion is brought to rest before and after. Its acceleration is
// reproduced where the stroke allows.
// A record's low frequencies ask for metres of travel for little acceleration. So rather than
// shrinking everything, the fit raises a zero-phase high-pass, keeping every acceleration
// above it one to one, and scales the whole only as far as it must. It tries 16 corners.
// Each gets the largest scale at which its displacement and the legs' speed fit the reach
// along the axis (runtime::reach_along, both ways from home). The fit keeps the corner that
// keeps the most acceleration. A displacement-bound record thus raises the corner, and a
// speed-bound one (slow legs) is scaled. Content above the low-pass (the stream's 50 ms
// points) is beyond what the platform is streamed, and is not asked for.
#pragma once

#include <string>
#include <vector>

#include "motion/motion_plan.hpp"
#include "params/profile.hpp"

namespace stewart::motion {

struct AccelRecord {
  double dt_s = 0.0;
  std::vector<double> accel_m_s2;
};

// Parses the CSV: a header; '#' lines skipped; the time column "t" or "time" (s, uniform to
// 0.1 % of the step); `column` the acceleration's name (empty: the first column after time);
// `in_g` multiplies by 9.80665. False with `error` (and the line) when the text is not such a
// record: no header, another column count, a value that is not a finite number, time not
// uniform, fewer than 16 rows.
bool parse_accel_record(const std::string& text, const std::string& column, bool in_g, AccelRecord& out,
                        std::string& error);
bool load_accel_record(const std::string& path, const std::string& column, bool in_g, AccelRecord& out,
                       std::string& error);

struct EarthquakeFit {
  int axis = 0;             // 0..2: x y z
  double margin = 0.2;      // of the reach and the leg speed kept spare
  double lowpass_hz = 5.0;  // what 50 ms stream points carry
  double min_highpass_hz = 0.1;
  double max_highpass_hz = 2.0;
  double pad_s = 2.0;      // rest before and after
  double out_dt_s = 0.01;  // the trajectory's step
};

struct EarthquakeResult {
  bool ok = false;
  std::string error;
  double highpass_hz = 0.0;  // the fit's corner
  double scale = 1.0;        // the whole motion's, when even max_highpass_hz did not fit
  double reach_plus_m = 0.0, reach_minus_m = 0.0, speed_limit_m_s = 0.0;  // along the axis, with the margin
  double peak_asked_m_s2 = 0.0, peak_done_m_s2 = 0.0;
  double rms_asked_m_s2 = 0.0, rms_done_m_s2 = 0.0;
  double peak_displacement_m = 0.0, peak_velocity_m_s = 0.0;
  // On the record's own step, padded: what was asked (the record, at rest in the pads) and
  // what the platform is asked to do, acceleration and displacement.
  double series_dt_s = 0.0;
  std::vector<double> asked_m_s2, done_m_s2, done_m;
  // From home up to the motion's centre (motion_centre), the displacement along the axis
  // about it, and back, at out_dt_s; done_m is from home.
  MotionPlan plan;
  PlanCheck check;  // the firmware's check of every point
};

EarthquakeResult fit_earthquake(const params::Profile& p, const AccelRecord& record, const EarthquakeFit& fit);

}  // namespace stewart::motion
