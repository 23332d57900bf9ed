// Where telemetry goes live besides the screen: PlotJuggler's UDP JSON and the Foxglove
// WebSocket server, fed by one LinkSession's telemetry (a platform's or a replay's).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "model/geometry.hpp"
#include "params/profile.hpp"
#include "protocol/link_messages.hpp"
#include "live/foxglove_server.hpp"
#include "link/link_session.hpp"
#include "live/plotjuggler.hpp"

namespace stewart::station {

// The Foxglove channels, in advertise order.
enum FoxgloveChannelId : std::uint32_t { kFoxTelemetry = 1, kFoxTf = 2, kFoxTfReference = 3, kFoxLegs = 4 };

class LiveOutputs {
 public:
  explicit LiveOutputs(const params::Profile& profile) : geometry_(model::make_geometry(profile.geometry)) {}
  bool open_plotjuggler(const std::string& host_port, std::string& error) {
    plotjuggler_ = std::make_unique<PlotJugglerSink>();
    return plotjuggler_->open(host_port, error);
  }
  // "PORT" (loopback) or "HOST:PORT".
  bool open_foxglove(const std::string& where, std::string& error);
  // Sends to every output that is open; `host_ns` stamps the Foxglove messages (log time).
  void publish(const protocol::Telemetry& t, std::int64_t host_ns);
  // Feeds it from `s`'s telemetry.
  void attach(LinkSession& s);
  bool active() const { return plotjuggler_ != nullptr || foxglove_ != nullptr; }
  FoxgloveServer* foxglove() { return foxglove_.get(); }

 private:
  model::JointGeometry geometry_;
  std::unique_ptr<PlotJugglerSink> plotjuggler_;
  std::unique_ptr<FoxgloveServer> foxglove_;
};

}  // namespace stewart::station
