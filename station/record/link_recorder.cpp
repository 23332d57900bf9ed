#include "record/link_recorder.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

#include "protocol/link_messages.hpp"
#include "protocol/signed_command.hpp"
#include "live/foxglove_messages.hpp"
#include "link/telemetry_view.hpp"

namespace stewart::record {

using nlohmann::json;

LinkRecorder::LinkRecorder(const params::Profile& profile)
    : profile_(profile), geometry_(model::make_geometry(profile.geometry)) {}

bool LinkRecorder::open(const std::string& path, const std::string& library) {
  if (!writer_.open(path, "", library)) return false;
  const std::uint16_t telemetry_schema =
      writer_.add_schema("stewart.Telemetry", "jsonschema", station::telemetry_schema());
  const std::uint16_t command_schema = writer_.add_schema("stewart.Command", "jsonschema", station::command_schema());
  const std::uint16_t reply_schema = writer_.add_schema("stewart.Reply", "jsonschema", station::reply_schema());
  const std::uint16_t timing_schema = writer_.add_schema("stewart.Timing", "jsonschema", station::timing_schema());
  const std::uint16_t tf_schema =
      writer_.add_schema("foxglove.FrameTransform", "jsonschema", station::frame_transform_schema());
  const std::uint16_t scene_schema =
      writer_.add_schema("foxglove.SceneUpdate", "jsonschema", station::scene_update_schema());
  const std::map<std::string, std::string> none;
  raw_to_ = writer_.add_channel(0, "/link/to_platform", kLinkBytesEncoding, {{"direction", "host to platform"}});
  raw_from_ = writer_.add_channel(0, "/link/from_platform", kLinkBytesEncoding, {{"direction", "platform to host"}});
  telemetry_ = writer_.add_channel(telemetry_schema, "/telemetry", "json", {{"profile", profile_.name}});
  commands_ = writer_.add_channel(command_schema, "/commands", "json", none);
  replies_ = writer_.add_channel(reply_schema, "/replies", "json", none);
  tf_ = writer_.add_channel(tf_schema, "/tf", "json", none);
  tf_ref_ = writer_.add_channel(tf_schema, "/tf_reference", "json", none);
  legs_ = writer_.add_channel(scene_schema, "/legs", "json", none);
  timing_ = writer_.add_channel(timing_schema, "/timing", "json", none);
  open_ = timing_ != 0;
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
  protocol::Timing timing{};
  if (protocol::decode_timing(p, n, timing) == protocol::LinkDecode::ok) {
    write_json(timing_, seq_timing_, host_ns, static_cast<std::int64_t>(timing.time_ms) * 1000000,
               station::timing_json(timing).dump());
    return;
  }
  protocol::Telemetry t{};
  if (protocol::decode_telemetry(p, n, t) != protocol::LinkDecode::ok) return;
  const std::int64_t fw_ns = static_cast<std::int64_t>(t.time_ms) * 1000000;
  write_json(telemetry_, seq_telemetry_, host_ns, fw_ns, station::telemetry_json(t).dump());
  std::string text;
  if (!station::frame_transform_json(t.estimate, "platform", host_ns, text)) return;
  write_json(tf_, seq_tf_, host_ns, fw_ns, text);
  if (station::frame_transform_json(t.reference, "platform_reference", host_ns, text)) {
    write_json(tf_ref_, seq_tf_ref_, host_ns, fw_ns, text);
  }
  write_json(legs_, seq_legs_, host_ns, fw_ns, station::legs_scene_json(geometry_, t, host_ns));
}

}  // namespace stewart::record
