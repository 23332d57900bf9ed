// An offboard controller in C++ on the station's library: a PD in task space that closes the
// loop over the link at the platform's 100 Hz, answering every telemetry frame with a pose
// setpoint (offboard_pose), as python/examples/offboard_pd.py does in Python. It steps z up
// 10 mm and back, on the real-time twin it starts (or a board: --udp, --serial), and prints
// how it tracked and the round trip of its setpoints: from each frame to the tick its answer
// arrived, and to the tick the fast loop took it (the platform's own figures, telemetry's
// offboard fields), with this program's own time from the frame to its send.
//
//   offboard_pd [--twin | --udp HOST:PORT | --serial DEV] [--seconds 6]
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "link/platform_link.hpp"
#include "protocol/link_messages.hpp"

using namespace stewart;

namespace {

constexpr double kKp = 3.0;      // 1/s: a velocity per metre (radian) of error
constexpr double kKd = 0.05;     // s: against the estimated rate
constexpr double kVMax = 0.015;  // m/s, rad/s: well inside a leg's 36 mm/s
constexpr double kLeadS = 0.01;  // the pose sent is a period ahead of the estimate
constexpr double kStepM = 0.010;

struct Frames {
  protocol::Telemetry latest{};
  unsigned long count = 0;
  std::chrono::steady_clock::time_point arrived{};
};

void on_frame(const protocol::Telemetry& t, void* ctx) {
  auto* f = static_cast<Frames*>(ctx);
  f->latest = t;
  ++f->count;
  f->arrived = std::chrono::steady_clock::now();
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return -1.0;
  std::sort(v.begin(), v.end());
  const std::size_t k = static_cast<std::size_t>(std::lround(p / 100.0 * static_cast<double>(v.size() - 1)));
  return v[k];
}

}  // namespace

int main(int argc, char** argv) {
  station::LinkSpec spec;
  double seconds = 6.0;
  CLI::App app{"offboard_pd: a PD in task space over the link at 100 Hz, and its round trip"};
  app.add_flag("--twin", spec.twin, "start the real-time twin (the default when no link is named)");
  app.add_option("--udp", spec.udp, "a platform at HOST:PORT");
  app.add_option("--serial", spec.serial, "a platform on this serial device");
  app.add_option("--twin-program", spec.twin_program, "the twin's stewart_sim");
  app.add_option("--seconds", seconds, "how long: up for half of it, then back")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  if (!(seconds > 1.0 && seconds <= 600.0)) {
    std::fprintf(stderr, "offboard_pd: --seconds wants 1..600\n");
    return 2;
  }
  if (spec.udp.empty() && spec.serial.empty()) spec.twin = true;
  if (spec.twin) spec.twin_args = {"--pot-error", "off"};

  station::PlatformLink link;
  std::string error;
  if (link.open(spec, true, error) != station::PlatformLink::Opened::ok) {
    std::fprintf(stderr, "offboard_pd: %s\n", error.c_str());
    return 2;
  }
  Frames frames;
  station::LinkSession& s = link.session();
  s.set_telemetry_sink(&on_frame, &frames);
  if (!link.attach(true, 5000, error)) {
    std::fprintf(stderr, "offboard_pd: %s\n", error.c_str());
    return 1;
  }
  if (!s.wait_until([&] { return frames.count > 0 && frames.latest.mode == 2; }, 20000)) {
    std::fprintf(stderr, "offboard_pd: the platform is not IDLE\n");
    return 1;
  }
  if (!s.request(protocol::make_command(protocol::MsgType::arm), 1000).acked()) {
    std::fprintf(stderr, "offboard_pd: arm refused\n");
    return 1;
  }
  unsigned long seen = frames.count;
  s.wait_until([&] { return frames.count > seen; }, 1000);
  float home[6];
  for (int i = 0; i < 6; ++i) home[i] = frames.latest.estimate[i];

  std::vector<double> arrival_ms, latency_ms, host_us;
  double settled_error_m = 0.0;
  std::uint32_t last_applied = 0, start_ms = 0, refused = 0;
  std::vector<std::uint16_t> sent;
  seen = frames.count;
  for (;;) {
    if (!s.wait_until([&] { return frames.count > seen; }, 1000)) {
      std::fprintf(stderr, "offboard_pd: no telemetry for a second\n");
      return 1;
    }
    seen = frames.count;
    const protocol::Telemetry f = frames.latest;
    if (start_ms == 0) start_ms = f.time_ms;
    const double t = (f.time_ms - start_ms) * 1e-3;
    if (t > seconds) break;
    const bool up = t < seconds / 2;
    protocol::Command c = protocol::make_command(protocol::MsgType::offboard_pose);
    c.frame_ms = f.time_ms;
    for (int i = 0; i < 6; ++i) {
      const double goal = home[i] + (i == 2 && up ? kStepM : 0.0);
      const double v = std::clamp(kKp * (goal - f.estimate[i]) - kKd * f.estimate[6 + i], -kVMax, kVMax);
      c.pose[i] = static_cast<float>(f.estimate[i] + v * kLeadS);
      c.rate[i] = static_cast<float>(v);
    }
    std::uint16_t seq = 0;
    if (!s.send(c, seq)) {
      std::fprintf(stderr, "offboard_pd: the transport refused a setpoint\n");
      return 1;
    }
    host_us.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - frames.arrived).count());
    sent.push_back(seq);
    if (f.offboard_frame_ms != 0 && f.offboard_frame_ms != last_applied) {
      last_applied = f.offboard_frame_ms;
      arrival_ms.push_back(f.offboard_arrival_ms);
      latency_ms.push_back(f.offboard_latency_ms);
    }
    if (up && t > seconds / 2 - 0.5) {  // the last half second up
      settled_error_m = std::fmax(settled_error_m, std::fabs(f.estimate[2] - (home[2] + kStepM)));
    }
  }
  for (std::uint16_t q : sent) {
    const protocol::Reply* r = s.answer(q);
    if (r != nullptr && r->type == protocol::MsgType::nack) ++refused;
  }
  s.request(protocol::make_command(protocol::MsgType::hold), 1000);
  s.request(protocol::make_command(protocol::MsgType::disarm), 1000);
  std::printf(
      "{\"setpoints\": %zu, \"refused_seen\": %u, \"z_settled_error_mm\": %.3f, "
      "\"arrival_ms\": {\"p50\": %g, \"p99\": %g, \"max\": %g}, "
      "\"latency_ms\": {\"p50\": %g, \"p99\": %g, \"max\": %g}, \"host_us\": {\"p50\": %.1f, \"p99\": %.1f, \"max\": "
      "%.1f}}\n",
      sent.size(), refused, settled_error_m * 1e3, percentile(arrival_ms, 50), percentile(arrival_ms, 99),
      percentile(arrival_ms, 100), percentile(latency_ms, 50), percentile(latency_ms, 99), percentile(latency_ms, 100),
      percentile(host_us, 50), percentile(host_us, 99), percentile(host_us, 100));
  return 0;
}
