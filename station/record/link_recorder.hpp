// A recording of a link session as MCAP (record/mcap_writer.hpp), for Foxglove and any
// MCAP reader: every link byte in both directions, and the decoded messages.
//
//   /link/to_platform, /link/from_platform   raw bytes as they crossed the link (no schema,
//                                            message encoding "stewart.link-bytes")
//   /telemetry   every telemetry frame, decoded (JSON; station/telemetry_view.hpp's fields)
//   /commands    every command sent, decoded (the key of provision_key is never written)
//   /replies     acks and nacks, with the nack's reason in words
//   /tf          the estimated pose as foxglove.FrameTransform, base -> platform
//   /tf_reference  the reference pose, base -> platform_reference
//   /legs        the six legs as a foxglove.SceneUpdate (lines from b_i to t + R p_i)
//
// Log time is the host's clock when the bytes crossed (the simulator's time in a lockstep
// run); publish time of the decoded telemetry, pose and legs is the firmware's own time
// (telemetry's time_ms); that of the raw bytes, commands and replies is their log time.
#pragma once

#include <cstdint>
#include <string>

#include "model/geometry.hpp"
#include "params/profile.hpp"
#include "protocol/link_frame.hpp"
#include "record/mcap_writer.hpp"
#include "link/link_tap.hpp"

namespace stewart::record {

inline constexpr const char* kLinkBytesEncoding = "stewart.link-bytes";

class LinkRecorder final : public station::LinkTap {
 public:
  // The platform's geometry draws the legs; `profile_name` goes in the file's metadata.
  explicit LinkRecorder(const params::Profile& profile);
  bool open(const std::string& path, const std::string& library);
  bool close();
  bool is_open() const { return open_; }
  const std::string& error() const { return writer_.error(); }
  std::uint64_t messages() const { return writer_.messages(); }

  void on_bytes(station::Direction d, const std::uint8_t* data, std::size_t n, std::int64_t host_ns) override;
  void on_payload(station::Direction d, const std::uint8_t* payload, std::size_t n, std::int64_t host_ns) override;

 private:
  void write_json(std::uint16_t channel, std::uint32_t& seq, std::int64_t log_ns, std::int64_t publish_ns,
                  const std::string& json);

  const params::Profile& profile_;
  model::JointGeometry geometry_;
  McapWriter writer_;
  bool open_ = false;
  std::uint16_t raw_to_ = 0, raw_from_ = 0, telemetry_ = 0, commands_ = 0, replies_ = 0, tf_ = 0, tf_ref_ = 0,
                legs_ = 0, timing_ = 0;
  std::uint32_t seq_raw_to_ = 0, seq_raw_from_ = 0, seq_telemetry_ = 0, seq_commands_ = 0, seq_replies_ = 0,
                seq_tf_ = 0, seq_tf_ref_ = 0, seq_legs_ = 0, seq_timing_ = 0;
};

}  // namespace stewart::record
