// The workspace queries as the operator's tools show them (stewart_model, the HMI,
// stewartctl): a finding of the firmware's command check in JSON and in words, a reach, and
// a slice of the workspace. Every answer comes from runtime::explain_pose and reach_along,
// the functions the firmware checks each command with.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "model/frames.hpp"
#include "runtime/command_check.hpp"
#include "runtime/workspace_query.hpp"

namespace stewart::station {

// {"ok", "reason", "limit", "leg" (1-based), "value", "bound", "over", "unit", "text"}; a
// goto's finding also has "at", the fraction of the way.
nlohmann::ordered_json finding_json(const runtime::PoseFinding& f, bool on_a_path = false);

// "leg 3 is 4.2 mm past its soft maximum of 495.0 mm", "the platform joint of leg 2 tilts
// 47.1 deg, past its 45.0 deg", "inside the workspace", ...
std::string finding_text(const runtime::PoseFinding& f);

// Every joint's tilt at the pose (deg), with the limits: {"base_deg":[6], "platform_deg":[6],
// "base_max_deg", "platform_max_deg"}.
nlohmann::ordered_json joint_angles_json(const runtime::CommandLimits& l, const model::Vec6& q);

// "Can I go there?" as stewartctl check and stewart.check answer it: the finding of the
// pose (or, with `from`, of a goto's whole path in duration_s) and, for a finite pose, every
// joint's tilt ("joints"). With `frames`, the poses are in the user's frames.
nlohmann::ordered_json pose_check_json(const runtime::CommandLimits& l, const model::Vec6& q,
                                       const model::Vec6* from = nullptr, double duration_s = 0.0,
                                       const model::UserFrames* frames = nullptr);

// A plane through `centre`, spanned by two pose axes (0..5: x y z roll pitch yaw), sampled
// on an n x n grid of half-widths half_a, half_b about the centre. Each cell is the limit
// that refuses it (PoseLimit as a number; 0 inside).
struct SliceSpec {
  model::Vec6 centre;        // a pose in `frames` (model/frames.hpp), as are the axes
  model::UserFrames frames;  // each cell judged where the platform would be; default: the base's
  int axis_a = 0;
  int axis_b = 1;
  double half_a = 0.3;
  double half_b = 0.3;
  int n = 121;
};
inline constexpr int kMaxSliceCells = 401;  // per side
// {"axes":[a,b], "centre":[6], "half":[..], "n", "a":[n], "b":[n], "cells":[[n] x n] (row per
// b), "limits":[names by code], "inside_fraction", "inside_area"}, or an "error".
nlohmann::ordered_json workspace_slice_json(const runtime::CommandLimits& l, const SliceSpec& s);

// A reach along one pose axis as the tools search it: the axis by name ("x" .. "yaw", "-x"
// for the other way), up to max (0.5 m or pi rad unless given), in steps of step (1 mm or
// 0.01 rad unless given), to 1 um or 10 urad. Fills `j` with {"along", "unit", "distance",
// "distance_deg" (angles), "limited", "max", "stop": finding}; false with `error` for an
// unknown axis or a search runtime::reach_along refuses. With `frames`, `from` and the axis
// are the user's.
bool axis_reach_json(const runtime::CommandLimits& l, const model::Vec6& from, const std::string& along, double max,
                     double step, nlohmann::ordered_json& j, std::string& error,
                     const model::UserFrames* frames = nullptr);
inline constexpr double kDefaultSearch = 0.0;  // max or step: the axis' default

// The pose axes' names, x y z roll pitch yaw, and -1 for another name.
int pose_axis(const std::string& name);
extern const char* const kPoseAxisNames[6];

}  // namespace stewart::station
