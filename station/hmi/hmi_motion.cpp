#include "hmi/hmi_motion.hpp"

#include "motion/motion_report.hpp"
#include "workspace/workspace_view.hpp"

namespace stewart::hmi {

using json = nlohmann::ordered_json;

namespace {

json decimated(const motion::Series& s) {
  const std::size_t rows = s.columns.empty() ? 0 : s.columns.front().size();
  const std::size_t every = rows / kMotionSeriesPoints + 1;
  json out = json::object();
  json t = json::array();
  for (std::size_t k = 0; k < rows; k += every) t.push_back(static_cast<double>(k) * s.dt_s);
  out["t"] = t;
  for (std::size_t c = 0; c < s.names.size(); ++c) {
    json v = json::array();
    for (std::size_t k = 0; k < rows; k += every) v.push_back(s.columns[c][k]);
    out[s.names[c]] = v;
  }
  return out;
}

void fill(json& out, const char* source, const motion::MotionPlan& plan, json summary, const motion::Series& s) {
  out = json::object();
  out["source"] = source;
  out["summary"] = std::move(summary);
  out["series"] = decimated(s);
  out["trajectory"] = motion::trajectory_text(plan);
  out["rows"] = plan.poses.size();
  out["length_s"] = plan.poses.empty() ? 0.0 : static_cast<double>(plan.poses.size() - 1) * plan.dt_s;
}

}  // namespace

bool motion_plan_json(const params::Profile& p, const Request& r, json& out, std::string& text) {
  if (r.source == "earthquake") {
    motion::AccelRecord record;
    if (!motion::parse_accel_record(r.csv, "", r.units == "g", record, text)) return false;
    motion::EarthquakeFit fit;
    fit.axis = r.axis;
    const motion::EarthquakeResult e = motion::fit_earthquake(p, record, fit);
    if (!e.ok) {
      text = e.error;
      return false;
    }
    const char* axis = station::kPoseAxisNames[r.axis];
    fill(out, "earthquake", e.plan, motion::earthquake_summary(e, axis), motion::earthquake_series(e));
    text = motion::earthquake_words(e, axis);
  } else if (r.source == "sea") {
    motion::SeaState s;
    s.spectrum = r.spectrum;
    s.significant_height_m = r.hs_m;
    s.peak_period_s = r.tp_s;
    s.heading_deg = r.heading_deg;
    motion::set_duration(s, r.duration_s);
    s.seed = r.seed;
    const motion::SeaResult sea = motion::sea_motion(p, s);
    if (!sea.ok) {
      text = sea.error;
      return false;
    }
    fill(out, "sea", sea.plan, motion::sea_summary(sea, s), motion::sea_series(sea, model::home_pose(p.geometry)));
    text = motion::sea_words(sea);
  } else {
    motion::VehicleRecord record;
    if (!motion::parse_vehicle_record(r.csv, record, text)) return false;
    motion::WashoutParams w;
    if (!motion::washout_from_json(r.washout, w, text)) return false;
    const motion::WashoutResult v = motion::washout(p, record, w);
    if (!v.ok) {
      text = v.error;
      return false;
    }
    fill(out, "vehicle", v.plan, motion::washout_summary(v), motion::washout_series(v, record, w));
    text = motion::washout_words(v);
  }
  return true;
}

}  // namespace stewart::hmi
