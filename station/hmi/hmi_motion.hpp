// The Operate panel's motion from the world: an earthquake record, a sea state or a vehicle's
// cues fitted to the workspace by the station's own code (station/motion, as stewartctl motion
// makes them), answered as the trajectory to stream, its summary, and its series of asked
// against done to plot. Nothing is sent to the platform.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "hmi/hmi_requests.hpp"
#include "params/profile.hpp"

namespace stewart::hmi {

// The series' points at most: every few rows, enough for a plot a panel wide.
inline constexpr std::size_t kMotionSeriesPoints = 600;

// Fills `out` with {"source", "summary", "series": {"t", names...}, "trajectory" (the CSV
// stream takes), "rows", "length_s"} and `text` with the fit in words; false with `text` the
// reason (a record that does not parse, a motion that does not fit).
bool motion_plan_json(const params::Profile& p, const Request& r, nlohmann::ordered_json& out, std::string& text);

}  // namespace stewart::hmi
