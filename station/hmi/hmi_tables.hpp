// What the page knows of the platform, sent to every tab when it connects: the firmware's
// own tables (modes, faults with their meaning, action and clear, counters, nack reasons,
// scenarios, controllers, calibration words, parameter meanings) and the geometry it draws
// and checks poses against. Nothing of it is typed into the page's JavaScript.
#pragma once

#include <nlohmann/json.hpp>

#include "model/frames.hpp"
#include "model/types.hpp"
#include "protocol/link_messages.hpp"
#include "params/profile.hpp"
#include "runtime/command_check.hpp"
#include "runtime/workspace_query.hpp"
#include "workspace/workspace_view.hpp"

namespace stewart::hmi {

nlohmann::ordered_json protocol_tables_json();

// A telemetry frame as the page takes it, live ("telemetry") or from a replay ("replay").
nlohmann::ordered_json telemetry_message(const char* type, const protocol::Telemetry& t, std::int64_t host_ns);

// Base and platform joints (m), the stroke and its soft limits, the home pose, and per
// axis the range a pose may move from home along that axis alone (the sliders' ends).
nlohmann::ordered_json geometry_json(const params::Profile& p, const runtime::CommandLimits& limits);

// How far from `home` the pose may go along `axis` alone, each way, with check_pose still
// accepting it: {low, high} (to 0.1 mm or 0.01 deg; runtime::reach_along), and never more
// than the reach below. With the joints' tilts checked, every axis ends inside it.
inline constexpr double kAxisReachM = 0.5;
inline constexpr double kAxisReachRad = 3.0;
void axis_range(const runtime::CommandLimits& limits, const model::Vec6& home, int axis, double& low, double& high,
                const model::UserFrames* frames = nullptr);
// Every axis' [low, high] about `home` ([[lo, hi] x 6]), in `frames` when given.
nlohmann::ordered_json axis_ranges_json(const runtime::CommandLimits& limits, const model::Vec6& home,
                                        const model::UserFrames* frames = nullptr);

// A pose checked as the firmware checks a goto's target: its legs, whether each is inside
// the soft limits, and the reason in words if not.
// `pose` is a user pose, in `frames` (model/frames.hpp: the platform's, by default): judged,
// and its legs and joints given, where the platform would be.
nlohmann::ordered_json pose_check_json(const runtime::CommandLimits& limits, const model::Vec6& pose,
                                       const model::UserFrames& frames = model::UserFrames());

}  // namespace stewart::hmi
