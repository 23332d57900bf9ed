// PlotJuggler's "UDP Server" source with its JSON parser: one flat JSON object per datagram,
// a "timestamp" in seconds (the firmware's time), every other field a number. Kept well
// under 2 KB per datagram (checked when a frame is built), so it never fragments.
#pragma once

#include <cstdint>
#include <string>

#include "protocol/link_messages.hpp"

namespace stewart::station {

inline constexpr std::size_t kPlotJugglerMaxDatagram = 2048;

// The flat object for one telemetry frame: pose/x_m ... pose/yaw_rad, reference/..., the
// rates, legs/1_m .. 6, duty/1 .. 6 (fraction), force/1_n .., timing and mode numbers.
std::string plotjuggler_json(const protocol::Telemetry& t);

class PlotJugglerSink {
 public:
  PlotJugglerSink() = default;
  ~PlotJugglerSink();
  PlotJugglerSink(const PlotJugglerSink&) = delete;
  PlotJugglerSink& operator=(const PlotJugglerSink&) = delete;
  bool open(const std::string& host_port, std::string& error);
  void send(const protocol::Telemetry& t);
  std::uint64_t sent() const { return sent_; }
  std::uint64_t failed() const { return failed_; }  // too large, or not sent

 private:
  int fd_ = -1;
  std::uint64_t sent_ = 0, failed_ = 0;
};

}  // namespace stewart::station
