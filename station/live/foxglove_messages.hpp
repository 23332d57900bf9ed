// The messages Foxglove understands without setup, built from a telemetry frame, and the
// JSON Schemas of every decoded channel: shared by the MCAP recorder (record/link_recorder)
// and the live WebSocket server (foxglove_server.hpp), so a recording and a live view show
// the same thing.
//   foxglove.FrameTransform   base -> platform (the estimate) or platform_reference
//   foxglove.SceneUpdate      the six legs, lines from b_i to t + R p_i, green mid-stroke
//                             turning red towards either end of the stroke
#pragma once

#include <cstdint>
#include <string>

#include "model/geometry.hpp"
#include "protocol/link_messages.hpp"

namespace stewart::station {

const std::string& telemetry_schema();
const std::string& command_schema();
const std::string& reply_schema();
const std::string& timing_schema();
const std::string& frame_transform_schema();
const std::string& scene_update_schema();

// False (and nothing written) when the pose is not finite.
bool frame_transform_json(const float* pose, const char* child_frame, std::int64_t stamp_ns, std::string& out);
std::string legs_scene_json(const model::JointGeometry& g, const protocol::Telemetry& t, std::int64_t stamp_ns);

}  // namespace stewart::station
