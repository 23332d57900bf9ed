// `stewartctl serve`'s logic: the link to the platform on one side, the browser tabs on the
// other (hmi_server.hpp). On the caller's thread, pumped by step(), like the command line's
// verbs: the heartbeat never stops while it works.
//
// What a tab may do:
// - every tab watches: telemetry at the platform's rate (dropped, never queued, for a slow
//   tab), the link's state ten times a second, every command and its answer as an event;
// - one tab at a time is in control and may command; another takes control only by asking
//   to take it over, which the page asks its operator to confirm;
// - disarm is taken from any tab, in control or not: every screen can stop the machine;
// - the tab in control sends "alive" a few times a second. If it closes, or goes silent
//   for kControllerSilenceMs, while the platform is moving or calibrating, the bridge
//   disarms it and no tab is in control (the platform's own link-loss failsafe covers
//   stewartctl itself). The time is a browser's, not a link's: a tab's main thread stalls
//   for a second now and then (garbage collection, a slow tablet drawing the 3D view).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hmi/hmi_requests.hpp"
#include "hmi/hmi_server.hpp"
#include "hmi/recordings.hpp"
#include "params/profile.hpp"
#include "runtime/command_check.hpp"
#include "trajectory/trajectory.hpp"
#include "link/link_session.hpp"
#include "live/live_outputs.hpp"
#include "link/param_client.hpp"
#include "link/stream_feeder.hpp"
#include "shared/control_arbiter.hpp"

namespace stewart::hmi {

struct BridgeConfig {
  std::string link_name;
  std::string recordings_dir = "recordings";
  int timeout_ms = 2000;
  station::LiveOutputs* live = nullptr;  // --foxglove / --plotjuggler, fed from the same telemetry
};

}  // namespace stewart::hmi

namespace stewart::station {
class SharedLink;
}

namespace stewart::hmi {

class HmiBridge {
 public:
  static constexpr int kControllerSilenceMs = 3000;
  static constexpr int kStatusPeriodMs = 100;
  static constexpr int kEventsPerStep = 64;

  HmiBridge(station::LinkSession& session, HmiServer& server, const params::Profile& profile, BridgeConfig config);
  ~HmiBridge();

  // Takes the tabs' messages, feeds a stream, watches the tab in control, sends the link's
  // state and replays; pumps the link for up to `poll_ms`.
  void step(int poll_ms);
  // At the end: disarms a moving platform, closes a recording, tells the tabs.
  void finish(const char* why);

  std::uint64_t controller() const { return arbiter_.controller(); }
  // Who is in control is decided for the tabs and the shared session's programs together.
  station::ControlArbiter& arbiter() { return arbiter_; }
  // The shared session (shared/shared_link.hpp), stepped and fed telemetry with the tabs.
  void set_shared(station::SharedLink* shared);

 private:
  void on_telemetry(const protocol::Telemetry& t);
  void on_event(const HmiEvent& e);
  void on_request(std::uint64_t client, const Request& r);
  void answer(std::uint64_t client, const Request& r, bool ok, const std::string& text,
              nlohmann::ordered_json extra = nlohmann::ordered_json::object());
  void event(const char* level, const std::string& text);
  void send_hello(std::uint64_t client);
  void send_status();
  void send_params(std::uint64_t client, bool to_all);
  bool command(std::uint64_t client, const Request& r, protocol::Command c);
  bool refresh_table(std::string& error);
  void stop_motion(const std::string& why);
  bool moving() const;
  void watch_controller();
  void feed_stream();
  void do_params(std::uint64_t client, const Request& r);
  void do_calibration(std::uint64_t client, const Request& r);
  void do_recording(std::uint64_t client, const Request& r);
  std::string who(std::uint64_t client) const;

  station::LinkSession& session_;
  HmiServer& server_;
  const params::Profile& profile_;
  BridgeConfig config_;
  runtime::CommandLimits limits_;
  station::ControlArbiter arbiter_;
  std::int64_t next_status_ns_ = 0;
  std::vector<station::ParamRow> rows_;
  std::vector<station::ParamRow> before_calibration_;
  bool calibration_pending_ = false;
  std::unique_ptr<scenarios::Trajectory> trajectory_;
  std::unique_ptr<station::StreamFeeder> feeder_;
  std::string stream_name_;
  std::uint64_t stream_client_ = 0;
  Recordings recordings_;
  station::SharedLink* shared_ = nullptr;
};

}  // namespace stewart::hmi
