#include "live/live_outputs.hpp"

#include "live/foxglove_messages.hpp"
#include "link/telemetry_view.hpp"

namespace stewart::station {

bool LiveOutputs::open_foxglove(const std::string& where, std::string& error) {
  const std::vector<FoxgloveChannel> channels = {
      {kFoxTelemetry, "/telemetry", "json", "stewart.Telemetry", telemetry_schema(), "jsonschema"},
      {kFoxTf, "/tf", "json", "foxglove.FrameTransform", frame_transform_schema(), "jsonschema"},
      {kFoxTfReference, "/tf_reference", "json", "foxglove.FrameTransform", frame_transform_schema(), "jsonschema"},
      {kFoxLegs, "/legs", "json", "foxglove.SceneUpdate", scene_update_schema(), "jsonschema"},
  };
  foxglove_ = std::make_unique<FoxgloveServer>();
  return foxglove_->start(where, channels, error);
}

void LiveOutputs::publish(const protocol::Telemetry& t, std::int64_t host_ns) {
  if (plotjuggler_) plotjuggler_->send(t);
  if (!foxglove_) return;
  const auto ts = static_cast<std::uint64_t>(host_ns);
  foxglove_->publish(kFoxTelemetry, ts, telemetry_json(t).dump());
  std::string text;
  // As in the recording: no pose, no transform and no legs.
  if (!frame_transform_json(t.estimate, "platform", host_ns, text)) return;
  foxglove_->publish(kFoxTf, ts, text);
  if (frame_transform_json(t.reference, "platform_reference", host_ns, text))
    foxglove_->publish(kFoxTfReference, ts, text);
  foxglove_->publish(kFoxLegs, ts, legs_scene_json(geometry_, t, host_ns));
}

void LiveOutputs::attach(LinkSession& s) {
  s.set_telemetry_sink(
      [](const protocol::Telemetry& t, void* ctx) { static_cast<LiveOutputs*>(ctx)->publish(t, host_now_ns()); }, this);
}

}  // namespace stewart::station
