#include "motion/motion_report.hpp"

#include <cmath>
#include <cstdio>

#include "workspace/workspace_view.hpp"

namespace stewart::motion {

using json = nlohmann::ordered_json;

namespace {

double length_s(const MotionPlan& p) {
  return p.poses.empty() ? 0.0 : static_cast<double>(p.poses.size() - 1) * p.dt_s;
}

}  // namespace

bool write_series(const Series& s, const std::string& path, std::string& error) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) {
    error = "cannot write " + path;
    return false;
  }
  std::fprintf(f, "t");
  for (const std::string& n : s.names) std::fprintf(f, ",%s", n.c_str());
  std::fprintf(f, "\n");
  const std::size_t rows = s.columns.empty() ? 0 : s.columns.front().size();
  for (std::size_t k = 0; k < rows; ++k) {
    std::fprintf(f, "%.4f", static_cast<double>(k) * s.dt_s);
    for (const std::vector<double>& c : s.columns) std::fprintf(f, ",%.7g", c[k]);
    std::fprintf(f, "\n");
  }
  const bool ok = std::fclose(f) == 0;
  if (!ok) error = "cannot write " + path;
  return ok;
}

json plan_check_json(const PlanCheck& c) {
  json j = station::finding_json(c.finding);
  if (c.index >= 0) j["row"] = c.index + 1;
  j["peak_leg_speed_m_s"] = c.peak_leg_speed_m_s;
  j["leg_speed_limit_m_s"] = c.leg_speed_limit_m_s;
  return j;
}

Series earthquake_series(const EarthquakeResult& r) {
  return {r.series_dt_s, {"asked_m_s2", "done_m_s2", "done_m"}, {r.asked_m_s2, r.done_m_s2, r.done_m}};
}

json earthquake_summary(const EarthquakeResult& r, const std::string& axis) {
  return {{"axis", axis},
          {"rows", r.plan.poses.size()},
          {"duration_s", length_s(r.plan)},
          {"highpass_hz", r.highpass_hz},
          {"scale", r.scale},
          {"reach_m", {r.reach_minus_m, r.reach_plus_m}},
          {"peak_asked_m_s2", r.peak_asked_m_s2},
          {"peak_done_m_s2", r.peak_done_m_s2},
          {"rms_asked_m_s2", r.rms_asked_m_s2},
          {"rms_done_m_s2", r.rms_done_m_s2},
          {"peak_displacement_m", r.peak_displacement_m},
          {"peak_velocity_m_s", r.peak_velocity_m_s},
          {"check", plan_check_json(r.check)}};
}

Series sea_series(const SeaResult& r, const model::Vec6& home) {
  Series s{r.plan.dt_s, {"heave_m", "roll_rad", "pitch_rad", "heave_done_m", "roll_done_rad", "pitch_done_rad"}, {}};
  s.columns.assign(6, std::vector<double>(r.plan.poses.size(), 0.0));
  const long n = static_cast<long>(r.ship.poses.size());
  if (n == 0) return s;
  const model::Vec6 centre = r.ship.poses.front();  // faded in: the centre itself
  const int axes[3] = {model::idx::kZ, model::idx::kRoll, model::idx::kPitch};
  for (std::size_t k = 0; k < r.plan.poses.size(); ++k) {
    const long j = static_cast<long>(k) - r.plan.motion_first;
    const model::Vec6 ship =
        j >= 0 && j < n ? model::Vec6(r.ship.poses[static_cast<std::size_t>(j)] - centre) : model::Vec6::Zero();
    const model::Vec6 done = r.plan.poses[k] - home;
    for (int c = 0; c < 3; ++c) {
      s.columns[static_cast<std::size_t>(c)][k] = ship(axes[c]);
      s.columns[static_cast<std::size_t>(c + 3)][k] = done(axes[c]);
    }
  }
  return s;
}

json sea_summary(const SeaResult& r, const SeaState& s) {
  return {{"spectrum", spectrum_name(s.spectrum)},
          {"hs_m", s.significant_height_m},
          {"tp_s", s.peak_period_s},
          {"heading_deg", s.heading_deg},
          {"rows", r.plan.poses.size()},
          {"heave_scale", r.scale},
          {"angle_scale", r.angle_scale},
          {"elevation_std_m", r.elevation_std_m},
          {"heave_std_m", r.heave_std_m},
          {"roll_std_deg", r.roll_std_rad / model::kDegToRad},
          {"pitch_std_deg", r.pitch_std_rad / model::kDegToRad},
          {"check", plan_check_json(r.check)}};
}

Felt felt_on(const std::vector<model::Vec6>& poses, double dt_s, double gravity_m_s2) {
  const std::size_t rows = poses.size();
  Felt f{std::vector<double>(rows), std::vector<double>(rows), std::vector<double>(rows)};
  for (std::size_t k = 0; k < rows; ++k) {
    const std::size_t b = k > 0 ? k - 1 : k, c = k + 1 < rows ? k + 1 : k;
    const model::Vec6& q = poses[k];
    const model::Vec6 accel =
        (k > 0 && k + 1 < rows) ? model::Vec6((poses[c] - 2.0 * q + poses[b]) / (dt_s * dt_s)) : model::Vec6::Zero();
    f.fx_m_s2[k] = accel(0) - gravity_m_s2 * std::sin(q(model::idx::kPitch));
    f.fy_m_s2[k] = accel(1) + gravity_m_s2 * std::sin(q(model::idx::kRoll));
    f.yaw_rate_rad_s[k] =
        c > b ? (poses[c](model::idx::kYaw) - poses[b](model::idx::kYaw)) / (static_cast<double>(c - b) * dt_s) : 0.0;
  }
  return f;
}

Series washout_series(const WashoutResult& r, const VehicleRecord& record, const WashoutParams& w) {
  const double dt = r.plan.dt_s;
  const long rest = std::lround(w.rest_s / dt), n = static_cast<long>(record.samples.size());
  const std::size_t rows = r.plan.poses.size();
  std::vector<double> fx(rows, 0.0), fy(rows, 0.0), wz(rows, 0.0);
  for (std::size_t k = 0; k < rows; ++k) {
    const long j = static_cast<long>(k) - r.plan.motion_first - rest;
    if (j >= 0 && j < n) {
      const VehicleSample& v = record.samples[static_cast<std::size_t>(j)];
      fx[k] = v.specific_force_m_s2[0];
      fy[k] = v.specific_force_m_s2[1];
      wz[k] = v.rate_rad_s[2];
    }
  }
  Felt f = felt_on(r.plan.poses, dt, w.gravity_m_s2);
  return {dt,
          {"fx_m_s2", "fy_m_s2", "wz_rad_s", "felt_fx_m_s2", "felt_fy_m_s2", "yaw_rate_rad_s"},
          {fx, fy, wz, std::move(f.fx_m_s2), std::move(f.fy_m_s2), std::move(f.yaw_rate_rad_s)}};
}

std::string earthquake_words(const EarthquakeResult& r, const std::string& axis) {
  char w[300];
  std::snprintf(w, sizeof w,
                "%zu rows, %.1f s along %s; high-pass %.2f Hz, scale %.2f; peak acceleration %.2f of %.2f m/s^2 asked, "
                "peak travel %.1f mm; every point accepted",
                r.plan.poses.size(), length_s(r.plan), axis.c_str(), r.highpass_hz, r.scale, r.peak_done_m_s2,
                r.peak_asked_m_s2, r.peak_displacement_m * 1e3);
  return w;
}

std::string sea_words(const SeaResult& r) {
  char w[300];
  std::snprintf(w, sizeof w,
                "%zu rows, %.1f s; the ship heaves %.2f m, rolls %.1f deg, pitches %.1f deg (std); heave scaled by "
                "%.3f and the angles by %.2f to fit; every point accepted",
                r.plan.poses.size(), length_s(r.plan), r.heave_std_m, r.roll_std_rad / model::kDegToRad,
                r.pitch_std_rad / model::kDegToRad, r.scale, r.angle_scale);
  return w;
}

std::string washout_words(const WashoutResult& r) {
  char w[300];
  std::snprintf(w, sizeof w,
                "%zu rows, %.1f s; the cues through the washout filter, scaled by %.2f to fit, tilt at most %.1f "
                "deg/s; every point accepted",
                r.plan.poses.size(), length_s(r.plan), r.scale, r.peak_tilt_rate_deg_s);
  return w;
}

json washout_parameters_json() {
  const WashoutParams defaults;
  json out = json::array();
  for (const WashoutField& f : kWashoutFields) {
    out.push_back({{"name", f.name}, {"option", f.option}, {"default", defaults.*(f.value)}, {"meaning", f.meaning}});
  }
  return out;
}

bool washout_from_json(const json& values, WashoutParams& out, std::string& error) {
  if (!values.is_object()) {
    error = "the washout parameters are an object of a name and a number each";
    return false;
  }
  WashoutParams w = out;
  for (const auto& item : values.items()) {
    const WashoutField* f = find_washout_field(item.key());
    if (f == nullptr) {
      error = "no washout parameter '" + item.key() + "'";
      return false;
    }
    if (!item.value().is_number() || !std::isfinite(item.value().get<double>())) {
      error = "washout parameter '" + item.key() + "' is not a finite number";
      return false;
    }
    w.*(f->value) = item.value().get<double>();
  }
  out = w;
  return true;
}

json washout_summary(const WashoutResult& r) {
  return {{"rows", r.plan.poses.size()},
          {"scale", r.scale},
          {"peak_tilt_rate_deg_s", r.peak_tilt_rate_deg_s},
          {"check", plan_check_json(r.check)}};
}

}  // namespace stewart::motion
