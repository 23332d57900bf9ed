// The verbs that need no link: the workspace queries (check, reach) on the firmware's own
// check for the --profile, and the motion sources (motion earthquake, motion sea) that make a
// trajectory file for `stream`.
#include "stewartctl/ctl.hpp"

#include <cmath>
#include <cstdio>

#include "cli/param_assignment.hpp"
#include "motion/motion_report.hpp"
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

// The frames check and reach answer in: --set's, or the base's.
model::UserFrames frames_of(const Options& o, const std::vector<std::string>& sets, const char* verb) {
  model::FrameParams f;
  std::string error;
  if (!apps::frames_from_sets(profile_of(o), sets, f, error)) throw UsageError{std::string(verb) + ": " + error};
  return model::UserFrames(f);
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

}  // namespace

int verb_check(const Options& o, const std::vector<double>& pose, bool radians, const std::vector<double>& from,
               double time_s, const std::vector<std::string>& frame_sets) {
  const runtime::CommandLimits limits = runtime::make_command_limits(profile_of(o));
  const model::UserFrames frames = frames_of(o, frame_sets, "check");
  const bool path = !from.empty();
  const model::Vec6 start = path ? pose_of(from, radians, "check --from") : model::Vec6::Zero();
  json j = station::pose_check_json(limits, pose_of(pose, radians, "check"), path ? &start : nullptr, time_s,
                                    frames.identity() ? nullptr : &frames);
  const bool ok = j["ok"].get<bool>();
  if (o.json) {
    j["verb"] = "check";
    print_json(j);
  } else {
    std::fprintf(ok ? stdout : stderr, "check: %s%s\n", ok ? "" : "refused, ", j["text"].get<std::string>().c_str());
    if (path && !ok && j["limit"] != "leg_speed") {
      std::fprintf(stderr, "check: found %.0f %% of the way\n", 100.0 * j["at"].get<double>());
    }
  }
  return ok ? kExitOk : kExitFailed;
}

int verb_reach(const Options& o, const std::vector<double>& pose, bool radians, const std::string& along,
               const std::vector<std::string>& frame_sets) {
  const model::UserFrames frames = frames_of(o, frame_sets, "reach");
  json j;
  std::string error;
  if (!station::axis_reach_json(runtime::make_command_limits(profile_of(o)), pose_of(pose, radians, "reach"), along,
                                station::kDefaultSearch, station::kDefaultSearch, j, error,
                                frames.identity() ? nullptr : &frames)) {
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
  if (ok && !a.series.empty()) ok = motion::write_series(motion::earthquake_series(r), a.series, error);
  json j = motion::earthquake_summary(r, a.axis);
  j["out"] = a.out;
  return written(o, "motion earthquake", ok, error, j, a.out + ": " + motion::earthquake_words(r, a.axis));
}

int verb_motion_sea(const Options& o, const SeaArgs& a) {
  motion::SeaState s;
  if (!motion::parse_spectrum(a.spectrum, s.spectrum)) throw UsageError{"motion sea: --spectrum is jonswap or pm"};
  s.significant_height_m = a.hs_m;
  s.peak_period_s = a.tp_s;
  s.heading_deg = a.heading_deg;
  motion::set_duration(s, a.duration_s);
  s.seed = a.seed;
  const motion::SeaResult r = motion::sea_motion(profile_of(o), s);
  if (!r.ok) return written(o, "motion sea", false, r.error, {}, "");
  std::string error;
  bool ok = motion::write_trajectory(r.plan, a.out, error);
  if (ok && !a.series.empty()) {
    ok = motion::write_series(motion::sea_series(r, model::home_pose(profile_of(o).geometry)), a.series, error);
  }
  json j = motion::sea_summary(r, s);
  j["out"] = a.out;
  return written(o, "motion sea", ok, error, j, a.out + ": " + motion::sea_words(r));
}

int verb_motion_washout(const Options& o, const WashoutArgs& a) {
  motion::VehicleRecord record;
  std::string error;
  if (!motion::load_vehicle_record(a.file, record, error)) return written(o, "motion washout", false, error, {}, "");
  const motion::WashoutResult r = motion::washout(profile_of(o), record, a.params);
  if (!r.ok) return written(o, "motion washout", false, r.error, {}, "");
  bool ok = motion::write_trajectory(r.plan, a.out, error);
  if (ok && !a.series.empty()) ok = motion::write_series(motion::washout_series(r, record, a.params), a.series, error);
  json j = motion::washout_summary(r);
  j["out"] = a.out;
  return written(o, "motion washout", ok, error, j, a.out + ": " + motion::washout_words(r));
}

}  // namespace stewart::ctl
