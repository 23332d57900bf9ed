#include "live/foxglove_messages.hpp"

#include <cmath>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "model/rotation.hpp"
#include "link/telemetry_view.hpp"
#include "params/profile.hpp"

namespace stewart::station {

namespace {

using nlohmann::json;

// The JSON Schemas of the decoded channels: what each field is, for a reader that has never
// seen the format. Foxglove's own types are recognised by their schema name.
const char* kCommandSchemaText =
    R"({"title":"stewart.Command","type":"object","description":"A command sent to the platform, decoded (docs/protocol.md).","properties":{"type":{"type":"string"},"seq":{"type":"integer"}},"required":["type","seq"]})";
const char* kReplySchemaText =
    R"({"title":"stewart.Reply","type":"object","description":"An ack or nack from the platform.","properties":{"type":{"type":"string","enum":["ack","nack"]},"seq":{"type":"integer"},"command":{"type":"string"},"command_seq":{"type":"integer"},"reason":{"type":"string"},"meaning":{"type":"string"}},"required":["type","command","command_seq"]})";
const char* kTimingHistogramSchema =
    R"({"type":["object","null"],"properties":{"count":{"type":"integer"},"p50_le_us":{"type":["integer","null"]},"p99_le_us":{"type":["integer","null"]},"max_us":{"type":"number"},"buckets":{"type":"array","items":{"type":"object","properties":{"below_us":{"type":["integer","null"]},"count":{"type":"integer"}}}}}})";
const char* kTimeSchema =
    R"({"type":"object","properties":{"sec":{"type":"integer","minimum":0},"nsec":{"type":"integer","minimum":0,"maximum":999999999}}})";

std::string make_frame_transform_schema() {
  return std::string(R"({"title":"foxglove.FrameTransform","type":"object","properties":{"timestamp":)") + kTimeSchema +
         R"(,"parent_frame_id":{"type":"string"},"child_frame_id":{"type":"string"},"translation":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}}},"rotation":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"},"w":{"type":"number"}}}}})";
}

std::string make_scene_update_schema() {
  const std::string vec3 =
      R"({"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}}})";
  const std::string color =
      R"({"type":"object","properties":{"r":{"type":"number"},"g":{"type":"number"},"b":{"type":"number"},"a":{"type":"number"}}})";
  const std::string pose =
      R"({"type":"object","properties":{"position":)" + vec3 +
      R"(,"orientation":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"},"w":{"type":"number"}}}}})";
  const std::string line =
      R"({"type":"object","properties":{"type":{"type":"integer","description":"0 LINE_STRIP, 1 LINE_LOOP, 2 LINE_LIST"},"pose":)" +
      pose +
      R"(,"thickness":{"type":"number"},"scale_invariant":{"type":"boolean"},"points":{"type":"array","items":)" +
      vec3 + R"(},"color":)" + color + R"(,"colors":{"type":"array","items":)" + color +
      R"(},"indices":{"type":"array","items":{"type":"integer"}}}})";
  const std::string entity =
      std::string(R"({"type":"object","properties":{"timestamp":)") + kTimeSchema +
      R"(,"frame_id":{"type":"string"},"id":{"type":"string"},"lifetime":)" + kTimeSchema +
      R"(,"frame_locked":{"type":"boolean"},"metadata":{"type":"array"},"arrows":{"type":"array"},"cubes":{"type":"array"},"spheres":{"type":"array"},"cylinders":{"type":"array"},"lines":{"type":"array","items":)" +
      line + R"(},"triangles":{"type":"array"},"texts":{"type":"array"},"models":{"type":"array"}}})";
  return R"({"title":"foxglove.SceneUpdate","type":"object","properties":{"deletions":{"type":"array"},"entities":{"type":"array","items":)" +
         entity + "}}}";
}

json stamp(std::int64_t ns) { return {{"sec", ns / 1000000000}, {"nsec", ns % 1000000000}}; }

json quaternion(const model::Mat3& r) {
  const Eigen::Quaterniond q(r);
  return {{"x", q.x()}, {"y", q.y()}, {"z", q.z()}, {"w", q.w()}};
}

json transform(std::int64_t ns, const char* child, const float* pose) {
  const model::Vec3 rpy(pose[3], pose[4], pose[5]);
  return {{"timestamp", stamp(ns)},
          {"parent_frame_id", "base"},
          {"child_frame_id", child},
          {"translation", {{"x", pose[0]}, {"y", pose[1]}, {"z", pose[2]}}},
          {"rotation", quaternion(model::rotation(rpy))}};
}

bool finite_pose(const float* pose) {
  for (int i = 0; i < 6; ++i) {
    if (!std::isfinite(pose[i])) return false;
  }
  return true;
}

// From the telemetry view's list (link/telemetry_view.hpp), so that the schema names what
// telemetry_json writes.
std::string make_telemetry_schema() {
  nlohmann::ordered_json properties = nlohmann::ordered_json::object();
  for (const TelemetryViewField& f : kTelemetryView) {
    nlohmann::ordered_json p{{"type", f.type}};
    if (f.items != nullptr) p["items"] = {{"type", f.items}};
    if (f.description != nullptr) p["description"] = f.description;
    properties[f.key] = p;
  }
  return nlohmann::ordered_json{
      {"title", "stewart.Telemetry"},
      {"type", "object"},
      {"description",
       "One telemetry frame of the Stewart platform firmware (docs/protocol.md), decoded. Poses "
       "are x y z in m and roll pitch yaw in rad; rates in m/s and rad/s."},
      {"properties", properties}}
      .dump();
}

}  // namespace

const std::string& telemetry_schema() {
  static const std::string s = make_telemetry_schema();
  return s;
}
const std::string& command_schema() {
  static const std::string s = kCommandSchemaText;
  return s;
}
const std::string& reply_schema() {
  static const std::string s = kReplySchemaText;
  return s;
}
const std::string& timing_schema() {
  static const std::string s =
      std::string(
          R"({"title":"stewart.Timing","type":"object","description":"The board's tick lateness and slow-step run time since boot, once a second (null tick_late: not measured by this board).","properties":{"time_ms":{"type":"integer"},"tick_late":)") +
      kTimingHistogramSchema + R"(,"slow_run":)" + kTimingHistogramSchema + "}}";
  return s;
}
const std::string& frame_transform_schema() {
  static const std::string s = make_frame_transform_schema();
  return s;
}
const std::string& scene_update_schema() {
  static const std::string s = make_scene_update_schema();
  return s;
}

bool frame_transform_json(const float* pose, const char* child_frame, std::int64_t stamp_ns, std::string& out) {
  if (!finite_pose(pose)) return false;
  out = transform(stamp_ns, child_frame, pose).dump();
  return true;
}

std::string legs_scene_json(const model::JointGeometry& g, const protocol::Telemetry& t, std::int64_t host_ns) {
  // The legs in the base frame: b_i to t + R p_i, green mid-stroke turning red towards
  // either end of the stroke.
  const model::Vec3 tr(t.estimate[0], t.estimate[1], t.estimate[2]);
  const model::Mat3 rot = model::rotation(model::Vec3(t.estimate[3], t.estimate[4], t.estimate[5]));
  json points = json::array(), colors = json::array();
  for (int i = 0; i < params::kLegs; ++i) {
    const model::Vec3 top = tr + rot * g.platform[i];
    const double stroke = (t.legs_m[i] - g.leg_min_m) / (g.leg_max_m - g.leg_min_m);
    const double effort =
        std::isfinite(stroke) ? 1.0 - 2.0 * std::fmin(std::fabs(stroke), std::fabs(1.0 - stroke)) : 1.0;
    const json c{{"r", 0.2 + 0.8 * effort}, {"g", 0.8 - 0.6 * effort}, {"b", 0.2}, {"a", 1.0}};
    points.push_back({{"x", g.base[i].x()}, {"y", g.base[i].y()}, {"z", g.base[i].z()}});
    points.push_back({{"x", top.x()}, {"y", top.y()}, {"z", top.z()}});
    colors.push_back(c);
    colors.push_back(c);
  }
  const json identity{{"position", {{"x", 0}, {"y", 0}, {"z", 0}}},
                      {"orientation", {{"x", 0}, {"y", 0}, {"z", 0}, {"w", 1}}}};
  const json line{{"type", 2},         {"pose", identity},
                  {"thickness", 0.01}, {"scale_invariant", false},
                  {"points", points},  {"color", {{"r", 0.2}, {"g", 0.8}, {"b", 0.2}, {"a", 1.0}}},
                  {"colors", colors},  {"indices", json::array()}};
  const json entity{{"timestamp", stamp(host_ns)}, {"frame_id", "base"},           {"id", "legs"},
                    {"lifetime", stamp(0)},        {"frame_locked", false},        {"metadata", json::array()},
                    {"arrows", json::array()},     {"cubes", json::array()},       {"spheres", json::array()},
                    {"cylinders", json::array()},  {"lines", json::array({line})}, {"triangles", json::array()},
                    {"texts", json::array()},      {"models", json::array()}};
  return json{{"deletions", json::array()}, {"entities", json::array({entity})}}.dump();
}

}  // namespace stewart::station
