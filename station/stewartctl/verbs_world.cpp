// The verbs that need no link: the workspace queries (check, reach) on the firmware's own
// check for the --profile, and the motion sources (motion earthquake, motion sea) that make a
// trajectory file for `stream`.
#include "stewartctl/ctl.hpp"

#include <cmath>
#include <cstdio>

#include "motion/earthquake.hpp"
#include "motion/sea_state.hpp"
#include "motion/washout.hpp"
#include "workspace/workspace_view.hpp"

namespace stewart::ctl {
namespace {

const params::Profile& profile_of(const Options& o) {
  const params::Profile* p = params::find_profile(o.profile.c_str());
  if (p == nullptr) throw UsageError{"unknown profile '" + o.profile + "' (paper or default)"};
  return *p;
}

// X Y Z in metres, ROLL PITCH YAW in degrees unless radians, as goto takes them.
model::Vec6 pose_of(const std::vector<double>& in, bool radians, const char* verb) {
  if (in.size() != 6) throw UsageError{std::string(verb) + " wants X Y Z ROLL PITCH YAW"};
  model::Vec6 q;
  for (int i = 0; i < 6; ++i) q(i) = in[static_cast<std::size_t>(i)] * (i >= 3 && !radians ? model::kDegToRad : 1.0);
  if (!q.allFinite()) throw UsageError{std::string(verb) + ": every value must be a finite number"};
  return q;
}

// The series a plot of asked against done is drawn from: t and columns, one row a step.
bool write_series(const std::string& path, const std::string& header, double dt_s,
                  const std::vector<const std::vector<double>*>& columns, std::string& error) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) {
    error = "cannot write " + path;
    return false;
  }
  std::fprintf(f, "%s\n", header.c_str());
  const std::size_t n = columns.empty() ? 0 : columns.front()->size();
  for (std::size_t k = 0; k < n; ++k) {
    std::fprintf(f, "%.4f", static_cast<double>(k) * dt_s);
    for (const std::vector<double>* c : columns) std::fprintf(f, ",%.7g", (*c)[k]);
    std::fprintf(f, "\n");
  }
  return std::fclose(f) == 0;
}

int written(const Options& o, const char* verb, bool ok, const std::string& error, json summary,
            const std::string& words) {
  if (!ok) {
    std::fprintf(stderr, "stewartctl: %s: %s\n", verb, error.c_str());
    return kExitFailed;
  }
  if (o.json) {
    summary["verb"] = verb;
    print_json(summary);
  } else {
    std::printf("%s: %s\n", verb, words.c_str());
  }
  return kExitOk;
}

json check_json(const motion::PlanCheck& c) {
  json j = station::finding_json(c.finding);
  if (c.index >= 0) j["row"] = c.index + 1;
  j["peak_leg_speed_m_s"] = c.peak_leg_speed_m_s;
  j["leg_speed_limit_m_s"] = c.leg_speed_limit_m_s;
  return j;
}

}  // namespace

int verb_check(const Options& o, const std::vector<double>& pose, bool radians, const std::vector<double>& from,
               double time_s) {
  const runtime::CommandLimits limits = runtime::make_command_limits(profile_of(o));
  const model::Vec6 q = pose_of(pose, radians, "check");
  const bool path = !from.empty();
  const runtime::PoseFinding f = path ? runtime::explain_goto(limits, pose_of(from, radians, "check --from"), q, time_s)
                                      : runtime::explain_pose(limits, q);
  json j = station::finding_json(f, path);
  j["joints"] = station::joint_angles_json(limits, q);
  if (o.json) {
    j["verb"] = "check";
    print_json(j);
  } else {
    std::fprintf(f.ok() ? stdout : stderr, "check: %s%s\n", f.ok() ? "" : "refused, ",
                 j["text"].get<std::string>().c_str());
    if (path && !f.ok() && f.limit != runtime::PoseLimit::leg_speed) {
      std::fprintf(stderr, "check: found %.0f %% of the way\n", 100.0 * f.at);
    }
  }
  return f.ok() ? kExitOk : kExitFailed;
}

int verb_reach(const Options& o, const std::vector<double>& pose, bool radians, const std::string& along) {
  json j;
  std::string error;
  if (!station::axis_reach_json(runtime::make_command_limits(profile_of(o)), pose_of(pose, radians, "reach"), along,
                                station::kDefaultSearch, station::kDefaultSearch, j, error)) {
    throw UsageError{"reach: " + error};
  }
  const bool angle = j["unit"] == "rad";
  const double distance = j["distance"].get<double>();
  const bool limited = j["limited"].get<bool>();
  char words[200];
  std::snprintf(words, sizeof words, "%.1f %s along %s%s%s", angle ? distance / model::kDegToRad : distance * 1e3,
                angle ? "deg" : "mm", along.c_str(), limited ? ", then " : " (the search's end)",
                limited ? j["stop"]["text"].get<std::string>().c_str() : "");
  return written(o, "reach", true, "", j, words);
}

int verb_motion_earthquake(const Options& o, const EarthquakeArgs& a) {
  const int axis = station::pose_axis(a.axis);
  if (axis < 0 || axis > 2) throw UsageError{"motion earthquake: --axis is x, y or z"};
  if (a.units != "g" && a.units != "m/s2") throw UsageError{"motion earthquake: --units is g or m/s2"};
  motion::AccelRecord record;
  std::string error;
  if (!motion::load_accel_record(a.file, a.column, a.units == "g", record, error)) {
    return written(o, "motion earthquake", false, error, {}, "");
  }
  motion::EarthquakeFit fit;
  fit.axis = axis;
  const motion::EarthquakeResult r = motion::fit_earthquake(profile_of(o), record, fit);
  if (!r.error.empty() && r.plan.poses.empty()) return written(o, "motion earthquake", false, r.error, {}, "");
  // Nothing is written for a motion the firmware would refuse.
  bool ok = r.ok && motion::write_trajectory(r.plan, a.out, error);
  if (!r.ok) error = r.error;
  if (ok && !a.series.empty()) {
    ok = write_series(a.series, "t,asked_m_s2,done_m_s2,done_m", r.series_dt_s,
                      {&r.asked_m_s2, &r.done_m_s2, &r.done_m}, error);
  }
  json j{{"out", a.out},
         {"axis", a.axis},
         {"rows", r.plan.poses.size()},
         {"duration_s", static_cast<double>(r.plan.poses.size() - 1) * r.plan.dt_s},
         {"highpass_hz", r.highpass_hz},
         {"scale", r.scale},
         {"reach_m", {r.reach_minus_m, r.reach_plus_m}},
         {"peak_asked_m_s2", r.peak_asked_m_s2},
         {"peak_done_m_s2", r.peak_done_m_s2},
         {"rms_asked_m_s2", r.rms_asked_m_s2},
         {"rms_done_m_s2", r.rms_done_m_s2},
         {"peak_displacement_m", r.peak_displacement_m},
         {"peak_velocity_m_s", r.peak_velocity_m_s},
         {"check", check_json(r.check)}};
  char words[320];
  std::snprintf(words, sizeof words,
                "%s: %zu rows, %.1f s along %s; high-pass %.2f Hz, scale %.2f; peak acceleration %.2f of %.2f m/s^2 "
                "asked, peak travel %.1f mm; every point accepted",
                a.out.c_str(), r.plan.poses.size(), j["duration_s"].get<double>(), a.axis.c_str(), r.highpass_hz,
                r.scale, r.peak_done_m_s2, r.peak_asked_m_s2, r.peak_displacement_m * 1e3);
  return written(o, "motion earthquake", ok, error, j, words);
}

int verb_motion_sea(const Options& o, const SeaArgs& a) {
  motion::SeaState s;
  if (a.spectrum == "pm") {
    s.spectrum = motion::WaveSpectrum::pierson_moskowitz;
  } else if (a.spectrum != "jonswap") {
    throw UsageError{"motion sea: --spectrum is jonswap or pm"};
  }
  s.significant_height_m = a.hs_m;
  s.peak_period_s = a.tp_s;
  s.heading_deg = a.heading_deg;
  s.duration_s = a.duration_s;
  // The fades in and out: 5 s, or a quarter of a shorter sea.
  s.ramp_s = std::fmin(s.ramp_s, 0.25 * a.duration_s);
  s.seed = a.seed;
  const motion::SeaResult r = motion::sea_motion(profile_of(o), s);
  if (!r.ok) return written(o, "motion sea", false, r.error, {}, "");
  std::string error;
  bool ok = motion::write_trajectory(r.plan, a.out, error);
  if (ok && !a.series.empty()) {
    // On the plan's rows: the ship's motion (at rest during the rise and the descent) and the
    // platform's, from home.
    std::vector<double> heave, roll, pitch, heave_done, roll_done, pitch_done;
    const model::Vec6 home = model::home_pose(profile_of(o).geometry);
    const long n = static_cast<long>(r.ship.poses.size());
    const model::Vec6 centre = r.ship.poses.front();  // faded in: the centre itself
    for (std::size_t k = 0; k < r.plan.poses.size(); ++k) {
      const long j = static_cast<long>(k) - r.plan.motion_first;
      const model::Vec6 ship =
          j >= 0 && j < n ? model::Vec6(r.ship.poses[static_cast<std::size_t>(j)] - centre) : model::Vec6::Zero();
      heave.push_back(ship(model::idx::kZ));
      roll.push_back(ship(model::idx::kRoll));
      pitch.push_back(ship(model::idx::kPitch));
      const model::Vec6 done = r.plan.poses[k] - home;
      heave_done.push_back(done(model::idx::kZ));
      roll_done.push_back(done(model::idx::kRoll));
      pitch_done.push_back(done(model::idx::kPitch));
    }
    ok = write_series(a.series, "t,heave_m,roll_rad,pitch_rad,heave_done_m,roll_done_rad,pitch_done_rad", r.plan.dt_s,
                      {&heave, &roll, &pitch, &heave_done, &roll_done, &pitch_done}, error);
  }
  json j{{"out", a.out},
         {"spectrum", a.spectrum},
         {"hs_m", a.hs_m},
         {"tp_s", a.tp_s},
         {"heading_deg", a.heading_deg},
         {"rows", r.plan.poses.size()},
         {"heave_scale", r.scale},
         {"angle_scale", r.angle_scale},
         {"elevation_std_m", r.elevation_std_m},
         {"heave_std_m", r.heave_std_m},
         {"roll_std_deg", r.roll_std_rad / model::kDegToRad},
         {"pitch_std_deg", r.pitch_std_rad / model::kDegToRad},
         {"check", check_json(r.check)}};
  char words[320];
  std::snprintf(words, sizeof words,
                "%s: %zu rows; the ship heaves %.2f m, rolls %.1f deg, pitches %.1f deg (std); heave scaled by %.3f "
                "and the angles by %.2f to fit; every point accepted",
                a.out.c_str(), r.plan.poses.size(), r.heave_std_m, r.roll_std_rad / model::kDegToRad,
                r.pitch_std_rad / model::kDegToRad, r.scale, r.angle_scale);
  return written(o, "motion sea", ok, error, j, words);
}

int verb_motion_washout(const Options& o, const WashoutArgs& a) {
  motion::VehicleRecord record;
  std::string error;
  if (!motion::load_vehicle_record(a.file, record, error)) return written(o, "motion washout", false, error, {}, "");
  const motion::WashoutResult r = motion::washout(profile_of(o), record, a.params);
  if (!r.ok) return written(o, "motion washout", false, r.error, {}, "");
  bool ok = motion::write_trajectory(r.plan, a.out, error);
  if (ok && !a.series.empty()) {
    // On the plan's rows: the vehicle's specific force and yaw rate (at rest outside the
    // record), and what a rider on the platform feels: its acceleration with gravity along
    // its tilt, f ~ (x'' - g sin pitch, y'' + g sin roll), and its yaw rate.
    const double dt = r.plan.dt_s, g = a.params.gravity_m_s2;
    const long rest = std::lround(a.params.rest_s / dt), n = static_cast<long>(record.samples.size());
    const std::size_t rows = r.plan.poses.size();
    std::vector<double> fx(rows), fy(rows), wz(rows), felt_x(rows), felt_y(rows), yaw_rate(rows);
    for (std::size_t k = 0; k < rows; ++k) {
      const long j = static_cast<long>(k) - r.plan.motion_first - rest;
      if (j >= 0 && j < n) {
        const motion::VehicleSample& v = record.samples[static_cast<std::size_t>(j)];
        fx[k] = v.specific_force_m_s2[0];
        fy[k] = v.specific_force_m_s2[1];
        wz[k] = v.rate_rad_s[2];
      }
      const std::size_t b = k > 0 ? k - 1 : k, c = k + 1 < rows ? k + 1 : k;
      const model::Vec6& q = r.plan.poses[k];
      const model::Vec6 accel = (k > 0 && k + 1 < rows)
                                    ? model::Vec6((r.plan.poses[c] - 2.0 * q + r.plan.poses[b]) / (dt * dt))
                                    : model::Vec6::Zero();
      felt_x[k] = accel(0) - g * std::sin(q(model::idx::kPitch));
      felt_y[k] = accel(1) + g * std::sin(q(model::idx::kRoll));
      yaw_rate[k] =
          (r.plan.poses[c](model::idx::kYaw) - r.plan.poses[b](model::idx::kYaw)) / (static_cast<double>(c - b) * dt);
    }
    ok = write_series(a.series, "t,fx_m_s2,fy_m_s2,wz_rad_s,felt_fx_m_s2,felt_fy_m_s2,yaw_rate_rad_s", dt,
                      {&fx, &fy, &wz, &felt_x, &felt_y, &yaw_rate}, error);
  }
  json j{{"out", a.out},
         {"rows", r.plan.poses.size()},
         {"scale", r.scale},
         {"peak_tilt_rate_deg_s", r.peak_tilt_rate_deg_s},
         {"check", check_json(r.check)}};
  char words[240];
  std::snprintf(words, sizeof words,
                "%s: %zu rows; the cues scaled by %.2f to fit, tilt at most %.1f deg/s; every point accepted",
                a.out.c_str(), r.plan.poses.size(), r.scale, r.peak_tilt_rate_deg_s);
  return written(o, "motion washout", ok, error, j, words);
}

}  // namespace stewart::ctl
