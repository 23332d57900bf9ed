#include "live/plotjuggler.hpp"

#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>

#include "link/link_transport.hpp"

namespace stewart::station {

namespace {

void field(std::string& out, const char* name, double v) {
  if (!std::isfinite(v)) return;  // JSON has no NaN: the sample is left out
  char buf[96];
  std::snprintf(buf, sizeof buf, ",\"%s\":%.9g", name, v);
  out += buf;
}

}  // namespace

std::string plotjuggler_json(const protocol::Telemetry& t) {
  static const char* const kAxes[6] = {"x_m", "y_m", "z_m", "roll_rad", "pitch_rad", "yaw_rad"};
  static const char* const kRates[6] = {"x_m_s", "y_m_s", "z_m_s", "roll_rad_s", "pitch_rad_s", "yaw_rad_s"};
  char ts[48];
  std::snprintf(ts, sizeof ts, "{\"timestamp\":%.3f", t.time_ms * 1e-3);
  std::string o = ts;
  char name[48];
  for (int i = 0; i < 6; ++i) {
    std::snprintf(name, sizeof name, "pose/%s", kAxes[i]);
    field(o, name, t.estimate[i]);
    std::snprintf(name, sizeof name, "reference/%s", kAxes[i]);
    field(o, name, t.reference[i]);
    std::snprintf(name, sizeof name, "rate/%s", kRates[i]);
    field(o, name, t.estimate[6 + i]);
    std::snprintf(name, sizeof name, "reference_rate/%s", kRates[i]);
    field(o, name, t.reference[6 + i]);
  }
  for (int i = 0; i < 6; ++i) {
    std::snprintf(name, sizeof name, "legs/%d_m", i + 1);
    field(o, name, t.legs_m[i]);
    std::snprintf(name, sizeof name, "duty/%d", i + 1);
    field(o, name, t.duty_q15[i] / 32768.0);
    std::snprintf(name, sizeof name, "force/%d_n", i + 1);
    field(o, name, t.force_n[i]);
  }
  field(o, "mode", t.mode);
  field(o, "faults", t.faults);
  field(o, "timing/fast_last_us", t.fast_last_ns * 1e-3);
  field(o, "timing/fast_max_us", t.fast_max_ns * 1e-3);
  field(o, "timing/slow_last_ms", t.slow_last_ns * 1e-6);
  field(o, "timing/slow_max_ms", t.slow_max_ns * 1e-6);
  o += '}';
  return o;
}

PlotJugglerSink::~PlotJugglerSink() {
  if (fd_ >= 0) close(fd_);
}

bool PlotJugglerSink::open(const std::string& host_port, std::string& error) {
  // Non-blocking: a full socket buffer loses the frame, it never stalls the session.
  fd_ = open_connected_udp(host_port, true, error);
  if (fd_ < 0) error = "--plotjuggler: " + error;
  return fd_ >= 0;
}

void PlotJugglerSink::send(const protocol::Telemetry& t) {
  const std::string j = plotjuggler_json(t);
  // Nobody listening (ECONNREFUSED) or a full buffer: the frame is lost, never waited for.
  if (j.size() >= kPlotJugglerMaxDatagram || ::send(fd_, j.data(), j.size(), 0) != static_cast<ssize_t>(j.size())) {
    ++failed_;
    return;
  }
  ++sent_;
}

}  // namespace stewart::station
