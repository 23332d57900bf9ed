#include "record/link_recorder.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

#include "model/kinematics.hpp"
#include "model/rotation.hpp"
#include "protocol/link_messages.hpp"
#include "protocol/signed_command.hpp"
#include "station/telemetry_view.hpp"

namespace stewart::record {

namespace {

using nlohmann::json;

// The JSON Schemas of the decoded channels: what each field is, for a reader that has never
// seen the format. Foxglove's own types are recognised by their schema name.
const char* kTelemetrySchema = R"({"title":"stewart.Telemetry","type":"object","description":"One telemetry frame of the Stewart platform firmware (docs/protocol.md), decoded. Poses are x y z in m and roll pitch yaw in rad; rates in m/s and rad/s.","properties":{"seq":{"type":"integer"},"time_ms":{"type":"integer","description":"firmware time since boot"},"mode":{"type":"string"},"controller":{"type":"string"},"scenario":{"type":"string"},"faults":{"type":"array","items":{"type":"string"}},"pose":{"type":"array","items":{"type":"number"}},"pose_rate":{"type":"array","items":{"type":"number"}},"reference":{"type":"array","items":{"type":"number"}},"reference_rate":{"type":"array","items":{"type":"number"}},"legs_m":{"type":"array","items":{"type":"number"}},"duty_q15":{"type":"array","items":{"type":"integer"}},"force_n":{"type":"array","items":{"type":"number"}},"counters":{"type":"object"},"fast_ns":{"type":"object"},"slow_ns":{"type":"object"},"link":{"type":"object"},"params":{"type":"object"},"calibration":{"type":"object"}}})";
const char* kCommandSchema = R"({"title":"stewart.Command","type":"object","description":"A command sent to the platform, decoded (docs/protocol.md).","properties":{"type":{"type":"string"},"seq":{"type":"integer"}},"required":["type","seq"]})";
const char* kReplySchema = R"({"title":"stewart.Reply","type":"object","description":"An ack or nack from the platform.","properties":{"type":{"type":"string","enum":["ack","nack"]},"seq":{"type":"integer"},"command":{"type":"string"},"command_seq":{"type":"integer"},"reason":{"type":"string"},"meaning":{"type":"string"}},"required":["type","command","command_seq"]})";
const char* kTimeSchema = R"({"type":"object","properties":{"sec":{"type":"integer","minimum":0},"nsec":{"type":"integer","minimum":0,"maximum":999999999}}})";

std::string frame_transform_schema() {
  return std::string(R"({"title":"foxglove.FrameTransform","type":"object","properties":{"timestamp":)") + kTimeSchema +
         R"(,"parent_frame_id":{"type":"string"},"child_frame_id":{"type":"string"},"translation":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}}},"rotation":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"},"w":{"type":"number"}}}}})";
}

std::string scene_update_schema() {
  const std::string vec3 = R"({"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}}})";
  const std::string color = R"({"type":"object","properties":{"r":{"type":"number"},"g":{"type":"number"},"b":{"type":"number"},"a":{"type":"number"}}})";
  const std::string pose = R"({"type":"object","properties":{"position":)" + vec3 +
                           R"(,"orientation":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"},"w":{"type":"number"}}}}})";
  const std::string line = R"({"type":"object","properties":{"type":{"type":"integer","description":"0 LINE_STRIP, 1 LINE_LOOP, 2 LINE_LIST"},"pose":)" +
                           pose + R"(,"thickness":{"type":"number"},"scale_invariant":{"type":"boolean"},"points":{"type":"array","items":)" +
                           vec3 + R"(},"color":)" + color + R"(,"colors":{"type":"array","items":)" + color +
                           R"(},"indices":{"type":"array","items":{"type":"integer"}}}})";
  const std::string entity = std::string(R"({"type":"object","properties":{"timestamp":)") + kTimeSchema +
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

}  // namespace

LinkRecorder::LinkRecorder(const params::Profile& profile)
    : profile_(profile), geometry_(model::make_geometry(profile.geometry)) {}

bool LinkRecorder::open(const std::string& path, const std::string& library) {
  if (!writer_.open(path, "", library)) return false;
  const std::uint16_t telemetry_schema = writer_.add_schema("stewart.Telemetry", "jsonschema", kTelemetrySchema);
  const std::uint16_t command_schema = writer_.add_schema("stewart.Command", "jsonschema", kCommandSchema);
  const std::uint16_t reply_schema = writer_.add_schema("stewart.Reply", "jsonschema", kReplySchema);
  const std::uint16_t tf_schema = writer_.add_schema("foxglove.FrameTransform", "jsonschema", frame_transform_schema());
  const std::uint16_t scene_schema = writer_.add_schema("foxglove.SceneUpdate", "jsonschema", scene_update_schema());
  const std::map<std::string, std::string> none;
  raw_to_ = writer_.add_channel(0, "/link/to_platform", kLinkBytesEncoding, {{"direction", "host to platform"}});
  raw_from_ = writer_.add_channel(0, "/link/from_platform", kLinkBytesEncoding, {{"direction", "platform to host"}});
  telemetry_ = writer_.add_channel(telemetry_schema, "/telemetry", "json", {{"profile", profile_.name}});
  commands_ = writer_.add_channel(command_schema, "/commands", "json", none);
  replies_ = writer_.add_channel(reply_schema, "/replies", "json", none);
  tf_ = writer_.add_channel(tf_schema, "/tf", "json", none);
  tf_ref_ = writer_.add_channel(tf_schema, "/tf_reference", "json", none);
  legs_ = writer_.add_channel(scene_schema, "/legs", "json", none);
  open_ = legs_ != 0;
  return open_;
}

bool LinkRecorder::close() {
  if (!open_) return true;
  open_ = false;
  return writer_.close();
}

void LinkRecorder::write_json(std::uint16_t channel, std::uint32_t& seq, std::int64_t log_ns, std::int64_t publish_ns,
                              const std::string& text) {
  writer_.write(channel, seq++, static_cast<std::uint64_t>(log_ns), static_cast<std::uint64_t>(publish_ns), text);
}

void LinkRecorder::on_bytes(station::Direction d, const std::uint8_t* data, std::size_t n, std::int64_t host_ns) {
  if (!open_) return;
  const bool to = d == station::Direction::to_platform;
  writer_.write(to ? raw_to_ : raw_from_, to ? seq_raw_to_++ : seq_raw_from_++, static_cast<std::uint64_t>(host_ns),
                static_cast<std::uint64_t>(host_ns), data, n);
}

void LinkRecorder::on_payload(station::Direction d, const std::uint8_t* p, std::size_t n, std::int64_t host_ns) {
  if (!open_) return;
  if (d == station::Direction::to_platform) {
    protocol::Command c{};
    const bool is_signed = n >= protocol::kSignatureSize &&
                           protocol::decode_command(p, n - protocol::kSignatureSize, c) == protocol::LinkDecode::ok;
    if (!is_signed && protocol::decode_command(p, n, c) != protocol::LinkDecode::ok) return;
    json j = station::command_json(c);
    j["signed"] = is_signed;
    write_json(commands_, seq_commands_, host_ns, host_ns, j.dump());
    return;
  }
  protocol::Reply r{};
  if (protocol::decode_reply(p, n, r) == protocol::LinkDecode::ok) {
    write_json(replies_, seq_replies_, host_ns, host_ns, station::reply_json(r).dump());
    return;
  }
  protocol::Telemetry t{};
  if (protocol::decode_telemetry(p, n, t) != protocol::LinkDecode::ok) return;
  const std::int64_t fw_ns = static_cast<std::int64_t>(t.time_ms) * 1000000;
  write_json(telemetry_, seq_telemetry_, host_ns, fw_ns, station::telemetry_json(t).dump());
  if (!finite_pose(t.estimate)) return;
  write_json(tf_, seq_tf_, host_ns, fw_ns, transform(host_ns, "platform", t.estimate).dump());
  if (finite_pose(t.reference)) {
    write_json(tf_ref_, seq_tf_ref_, host_ns, fw_ns, transform(host_ns, "platform_reference", t.reference).dump());
  }
  // The legs in the base frame: b_i to t + R p_i, green mid-stroke turning red towards
  // either end of the stroke.
  const model::Vec3 tr(t.estimate[0], t.estimate[1], t.estimate[2]);
  const model::Mat3 rot = model::rotation(model::Vec3(t.estimate[3], t.estimate[4], t.estimate[5]));
  json points = json::array(), colors = json::array();
  for (int i = 0; i < params::kLegs; ++i) {
    const model::Vec3 top = tr + rot * geometry_.platform[i];
    const double stroke = (t.legs_m[i] - geometry_.leg_min_m) / (geometry_.leg_max_m - geometry_.leg_min_m);
    const double effort = std::isfinite(stroke) ? 1.0 - 2.0 * std::fmin(std::fabs(stroke), std::fabs(1.0 - stroke)) : 1.0;
    const json c{{"r", 0.2 + 0.8 * effort}, {"g", 0.8 - 0.6 * effort}, {"b", 0.2}, {"a", 1.0}};
    points.push_back({{"x", geometry_.base[i].x()}, {"y", geometry_.base[i].y()}, {"z", geometry_.base[i].z()}});
    points.push_back({{"x", top.x()}, {"y", top.y()}, {"z", top.z()}});
    colors.push_back(c);
    colors.push_back(c);
  }
  const json identity{{"position", {{"x", 0}, {"y", 0}, {"z", 0}}}, {"orientation", {{"x", 0}, {"y", 0}, {"z", 0}, {"w", 1}}}};
  const json line{{"type", 2},  {"pose", identity}, {"thickness", 0.01}, {"scale_invariant", false},
                  {"points", points}, {"color", {{"r", 0.2}, {"g", 0.8}, {"b", 0.2}, {"a", 1.0}}},
                  {"colors", colors}, {"indices", json::array()}};
  const json entity{{"timestamp", stamp(host_ns)}, {"frame_id", "base"}, {"id", "legs"},
                    {"lifetime", stamp(0)},        {"frame_locked", false}, {"metadata", json::array()},
                    {"arrows", json::array()},     {"cubes", json::array()}, {"spheres", json::array()},
                    {"cylinders", json::array()},  {"lines", json::array({line})}, {"triangles", json::array()},
                    {"texts", json::array()},      {"models", json::array()}};
  write_json(legs_, seq_legs_, host_ns, fw_ns, json{{"deletions", json::array()}, {"entities", json::array({entity})}}.dump());
}

}  // namespace stewart::record
