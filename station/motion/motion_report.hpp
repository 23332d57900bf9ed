// A motion source's result as the tools show it (stewartctl motion, the Python client's
// stewart.motion): its summary in JSON, and the series of what was asked against what the
// platform is asked to do, from which the plots of docs/motion.md are drawn.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "motion/earthquake.hpp"
#include "motion/sea_state.hpp"
#include "motion/washout.hpp"

namespace stewart::motion {

// Columns at a uniform step: t is k * dt_s, then one column per name.
struct Series {
  double dt_s = 0.0;
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
};

// The CSV: "t,NAME,..." then a row a step. False with `error` when it cannot be written.
bool write_series(const Series& s, const std::string& path, std::string& error);

// {finding (runtime's, in words), "row" (1-based, when refused), "peak_leg_speed_m_s",
// "leg_speed_limit_m_s"}.
nlohmann::ordered_json plan_check_json(const PlanCheck& c);

// On the record's own step: asked_m_s2, done_m_s2, done_m (from home).
Series earthquake_series(const EarthquakeResult& r);
nlohmann::ordered_json earthquake_summary(const EarthquakeResult& r, const std::string& axis);

// On the plan's rows, from home: the ship's heave_m, roll_rad, pitch_rad (at rest during the
// rise and the descent), and the platform's heave_done_m, roll_done_rad, pitch_done_rad.
Series sea_series(const SeaResult& r, const model::Vec6& home);
nlohmann::ordered_json sea_summary(const SeaResult& r, const SeaState& s);

// What a rider feels on a pose series at dt_s: its acceleration (central differences) with
// gravity along its tilt, f ~ (x'' - g sin pitch, y'' + g sin roll), and its yaw rate.
struct Felt {
  std::vector<double> fx_m_s2, fy_m_s2, yaw_rate_rad_s;
};
Felt felt_on(const std::vector<model::Vec6>& poses, double dt_s, double gravity_m_s2);

// On the plan's rows: the vehicle's fx_m_s2, fy_m_s2, wz_rad_s (at rest outside the record)
// and what is felt, felt_fx_m_s2, felt_fy_m_s2, yaw_rate_rad_s.
Series washout_series(const WashoutResult& r, const VehicleRecord& record, const WashoutParams& w);
nlohmann::ordered_json washout_summary(const WashoutResult& r);

// The washout filter's parameters from their table (kWashoutFields): [{name, option, default,
// meaning}], which the HMI draws its fields from and Python's washout_parameters() lists.
nlohmann::ordered_json washout_parameters_json();
// `values` ({name: number}) over the defaults: false with `error` naming an unknown parameter
// or a value that is not a finite number (check_washout judges the values' sense).
bool washout_from_json(const nlohmann::ordered_json& values, WashoutParams& out, std::string& error);

// The summary in words, as stewartctl prints it after the file's name and the HMI shows it:
// the plan's length, what was fitted and how it was scaled, and that every point passed.
std::string earthquake_words(const EarthquakeResult& r, const std::string& axis);
std::string sea_words(const SeaResult& r);
std::string washout_words(const WashoutResult& r);

}  // namespace stewart::motion
