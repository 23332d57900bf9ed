// The live verb: vehicle cues from motion-simulator software over UDP, through the washout
// filter (motion/live_cues.hpp), to the platform as offboard pose setpoints, one answering
// each telemetry frame.
#include "stewartctl/ctl.hpp"

#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <string>
#include <vector>

#include "link/link_transport.hpp"
#include "link/telemetry_view.hpp"
#include "motion/live_cues.hpp"
#include "motion/motion_report.hpp"
#include "runtime/command_check.hpp"

namespace stewart::ctl {
namespace {

using Clock = std::chrono::steady_clock;

// The cues' socket, bound for the verb's length and closed after.
class CueSocket {
 public:
  ~CueSocket() {
    if (fd_ >= 0) ::close(fd_);
  }
  // "PORT" (on 127.0.0.1: only this machine's programs) or "ADDRESS:PORT".
  bool open(const std::string& listen, std::string& error) {
    std::string host;
    std::uint16_t port = 0;
    if (!station::split_host_port(listen.find(':') == std::string::npos ? "127.0.0.1:" + listen : listen, host, port)) {
      error = "--listen is PORT or ADDRESS:PORT (an IPv4 address), not '" + listen + "'";
      return false;
    }
    fd_ = station::open_bound_udp(host, port, error);
    return fd_ >= 0;
  }
  // The next datagram waiting, its length; -1 when none. Longer ones are cut (and refused).
  long receive(char* buf, std::size_t size) const {
    const ssize_t n = ::recv(fd_, buf, size, MSG_TRUNC);
    return n < 0 ? -1 : static_cast<long>(n);
  }

 private:
  int fd_ = -1;
};

struct Tracking {
  double sum_m2 = 0.0, max_m = 0.0, sum_rad2 = 0.0, max_rad = 0.0;
  long n = 0;
  void add(const model::Vec6& setpoint, const float (&estimate)[12]) {
    double e_m = 0.0, e_rad = 0.0;
    for (int i = 0; i < 3; ++i) {
      e_m += std::pow(estimate[i] - setpoint(i), 2);
      e_rad += std::pow(estimate[3 + i] - setpoint(3 + i), 2);
    }
    sum_m2 += e_m;
    sum_rad2 += e_rad;
    max_m = std::fmax(max_m, std::sqrt(e_m));
    max_rad = std::fmax(max_rad, std::sqrt(e_rad));
    ++n;
  }
  double rms_m() const { return n > 0 ? std::sqrt(sum_m2 / static_cast<double>(n)) : 0.0; }
  double rms_rad() const { return n > 0 ? std::sqrt(sum_rad2 / static_cast<double>(n)) : 0.0; }
};

// The series of a live session, a row a frame handled: the vehicle's cues as the filter took
// them (at rest when none was fresh, and outside the cues), the setpoint, and the platform's
// estimate. A frame the link lost leaves a gap in the platform's time; the rows are put on a
// uniform grid of its time (linear between the frames) before what is felt is worked out.
struct LiveSeries {
  std::vector<double> time_s;
  std::vector<model::Vec6> cues, setpoints, estimates;  // cues: fx fy fz wx wy wz
  static std::vector<model::Vec6> on_grid(const std::vector<double>& t, const std::vector<model::Vec6>& v,
                                          double dt_s) {
    std::vector<model::Vec6> out;
    std::size_t j = 0;
    for (double at = t.front(); at <= t.back() + 1e-9; at += dt_s) {
      while (j + 2 < t.size() && t[j + 1] < at) ++j;
      const double span = t[j + 1] - t[j];
      const double w = span > 0.0 ? std::fmin(1.0, std::fmax(0.0, (at - t[j]) / span)) : 0.0;
      out.push_back(v[j] + w * (v[j + 1] - v[j]));
    }
    return out;
  }
  bool write(const std::string& path, double dt_s, double gravity_m_s2, std::string& error) const {
    if (time_s.size() < 2) {
      error = "no series: fewer than two frames";
      return false;
    }
    const std::vector<model::Vec6> c = on_grid(time_s, cues, dt_s);
    const motion::Felt asked = motion::felt_on(on_grid(time_s, setpoints, dt_s), dt_s, gravity_m_s2);
    const motion::Felt done = motion::felt_on(on_grid(time_s, estimates, dt_s), dt_s, gravity_m_s2);
    std::vector<double> fx, fy, wz;
    for (const model::Vec6& v : c) {
      fx.push_back(v(0));
      fy.push_back(v(1));
      wz.push_back(v(5));
    }
    motion::Series s{dt_s,
                     {"fx_m_s2", "fy_m_s2", "wz_rad_s", "felt_fx_m_s2", "felt_fy_m_s2", "yaw_rate_rad_s",
                      "done_felt_fx_m_s2", "done_felt_fy_m_s2", "done_yaw_rate_rad_s"},
                     {fx, fy, wz, asked.fx_m_s2, asked.fy_m_s2, asked.yaw_rate_rad_s, done.fx_m_s2, done.fy_m_s2,
                      done.yaw_rate_rad_s}};
    return motion::write_series(s, path, error);
  }
};

const char* phase_name(motion::LiveCues::Phase p) {
  switch (p) {
    case motion::LiveCues::Phase::rise: return "rise";
    case motion::LiveCues::Phase::cues: return "cues";
    case motion::LiveCues::Phase::fade: return "fade";
    case motion::LiveCues::Phase::descent: return "descent";
    case motion::LiveCues::Phase::done: return "done";
  }
  return "?";
}

// Setpoints sent and not yet answered are looked at once they are this many frames old.
constexpr std::size_t kAnswerLag = 3;

}  // namespace

int verb_motion_live(const Options& o, const LiveArgs& a) {
  motion::CueFormat format;
  std::string error;
  if (!motion::parse_cue_format(a.fields, a.accel_units, a.rate_units, format, error)) {
    throw UsageError{"motion live: " + error};
  }
  if (!(a.seconds >= 0.0 && a.seconds <= 86400.0)) throw UsageError{"motion live: --seconds wants 0 (no end) to 86400"};
  if (!(a.input_timeout_s > 0.0 && a.input_timeout_s <= 10.0)) {
    throw UsageError{"motion live: --input-timeout wants above 0 and at most 10 s"};
  }
  const params::Profile* profile = params::find_profile(o.profile.c_str());
  if (profile == nullptr) throw UsageError{"unknown profile '" + o.profile + "' (paper or default)"};
  const runtime::CommandLimits limits = runtime::make_command_limits(*profile);
  motion::LiveCues cues(limits, model::home_pose(profile->geometry), a.params, profile->dt_s, a.scale);
  if (!cues.ok()) throw UsageError{"motion live: " + cues.error()};
  CueSocket socket;
  if (!socket.open(a.listen, error)) {
    std::fprintf(stderr, "stewartctl: motion live: %s\n", error.c_str());
    return kExitFailed;
  }
  Connection c(o);
  int rc = c.open();
  if (rc < 0) rc = c.attach();
  if (rc >= 0) return rc;
  if (!confirm(o, "motion live: vehicle cues from UDP " + a.listen + " through the washout filter, scale " +
                      std::to_string(a.scale).substr(0, 4) +
                      (a.seconds > 0 ? ", for " + std::to_string(a.seconds).substr(0, 6) + " s" : ", until Ctrl-C"))) {
    return kExitFailed;
  }
  rc = ensure_armed(o, c);
  if (rc >= 0) return rc;
  station::LinkSession& s = c.session();
  model::Vec6 from;
  for (int i = 0; i < 6; ++i) from(i) = s.telemetry().reference[i];
  cues.begin(from);
  if (!o.json) {
    std::fprintf(stderr, "motion live: listening on %s; rising to the centre, then the cues; Ctrl-C ends them\n",
                 a.listen.c_str());
  }

  long datagrams = 0, malformed = 0, stale_periods = 0, periods = 0, refused = 0;
  std::string first_malformed, failure;
  motion::VehicleSample latest{};
  bool have_sample = false, stale_said = false, interrupted_once = false;
  Clock::time_point last_arrival{};
  std::deque<std::uint16_t> unanswered;
  Tracking tracking;
  model::Vec6 previous = from;
  const motion::VehicleSample rest = motion::at_rest(a.params);
  const std::uint32_t frame_ms = static_cast<std::uint32_t>(std::lround(profile->dt_s * 1000.0));
  std::uint32_t last_frame_ms = 0;
  long frame_gaps = 0;
  LiveSeries series;
  std::uint32_t seen = s.health().telemetry, cues_start_ms = 0;
  char buf[motion::kMaxDatagramBytes + 1];
  // Bounded: the phases end by themselves once finish() is called, which --seconds, Ctrl-C,
  // a refusal or the platform leaving RUN do.
  while (cues.phase() != motion::LiveCues::Phase::done) {
    if (!s.wait_until([&] { return s.health().telemetry != seen || g_interrupted != 0; }, 1000)) {
      failure = "no telemetry for a second";
      break;
    }
    if (g_interrupted != 0) {
      // The first Ctrl-C ends the cues softly (fade, descent); a second disarms.
      if (interrupted_once) return interrupted(o, c);
      interrupted_once = true;
      g_interrupted = 0;
      cues.finish();
      if (!o.json) std::fprintf(stderr, "motion live: ending: the cues fade out, then home (Ctrl-C again disarms)\n");
      continue;
    }
    seen = s.health().telemetry;
    const protocol::Telemetry t = s.telemetry();
    if (mode_of(s) != runtime::Mode::run) {
      failure = std::string("the platform left RUN (") + station::mode_name(t.mode) + ")";
      break;
    }
    for (int k = 0; k < 64; ++k) {
      const long n = socket.receive(buf, motion::kMaxDatagramBytes + 1);
      if (n < 0) break;
      ++datagrams;
      motion::VehicleSample v;
      std::string why;
      if (motion::parse_cue_datagram(buf, static_cast<std::size_t>(n), format, a.params.gravity_m_s2, v, why)) {
        latest = v;
        have_sample = true;
        last_arrival = Clock::now();
      } else if (malformed++ == 0) {
        first_malformed = why;
        std::fprintf(stderr, "stewartctl: motion live: a datagram refused (%s); the rest are counted\n", why.c_str());
      }
    }
    const bool fresh =
        have_sample && std::chrono::duration<double>(Clock::now() - last_arrival).count() <= a.input_timeout_s;
    const bool in_cues = cues.phase() == motion::LiveCues::Phase::cues;
    if (in_cues) {
      if (cues_start_ms == 0) cues_start_ms = t.time_ms;
      if (!fresh) ++stale_periods;
      if (!fresh && !stale_said && !o.json) {
        std::fprintf(stderr, "motion live: no cues for %.1f s: the vehicle is taken at rest\n", a.input_timeout_s);
      }
      stale_said = !fresh;
      if (a.seconds > 0.0 && (t.time_ms - cues_start_ms) * 1e-3 >= a.seconds) cues.finish();
    }
    const motion::VehicleSample used = fresh ? latest : rest;
    const bool filtered =
        cues.phase() == motion::LiveCues::Phase::cues || cues.phase() == motion::LiveCues::Phase::fade;
    const motion::LiveSetpoint sp = cues.step(fresh ? &latest : nullptr);
    protocol::Command cmd = protocol::make_command(MsgType::offboard_pose);
    cmd.frame_ms = t.time_ms;
    for (int i = 0; i < 6; ++i) {
      cmd.pose[i] = static_cast<float>(sp.pose(i));
      cmd.rate[i] = static_cast<float>(sp.rate(i));
    }
    std::uint16_t seq = 0;
    if (!s.send(cmd, seq)) {
      failure = "the transport refused a setpoint";
      break;
    }
    unanswered.push_back(seq);
    ++periods;
    // The frame's estimate against the setpoint the platform was following when it was made:
    // the one sent a frame before.
    if (in_cues && periods > 1) tracking.add(previous, t.estimate);
    previous = sp.pose;
    if (last_frame_ms != 0 && t.time_ms - last_frame_ms > frame_ms) ++frame_gaps;
    last_frame_ms = t.time_ms;
    if (!a.series.empty()) {
      const motion::VehicleSample& v = filtered ? used : rest;
      model::Vec6 cue, e;
      cue << v.specific_force_m_s2[0], v.specific_force_m_s2[1], v.specific_force_m_s2[2], v.rate_rad_s[0],
          v.rate_rad_s[1], v.rate_rad_s[2];
      for (int i = 0; i < 6; ++i) e(i) = t.estimate[i];
      series.time_s.push_back(t.time_ms * 1e-3);
      series.cues.push_back(cue);
      series.setpoints.push_back(sp.pose);
      series.estimates.push_back(e);
    }
    while (unanswered.size() > kAnswerLag) {
      const protocol::Reply* r = s.answer(unanswered.front());
      if (r != nullptr && r->type == MsgType::nack) {
        ++refused;
        failure = std::string("a setpoint was refused: ") + protocol::meaning(r->reason);
      }
      unanswered.pop_front();
    }
    if (!failure.empty()) break;
  }
  const protocol::Telemetry& t = s.telemetry();
  const double limited_share =
      cues.cue_steps() > 0 ? static_cast<double>(cues.limited_steps()) / static_cast<double>(cues.cue_steps()) : 0.0;
  bool ok = failure.empty();
  if (!a.series.empty() && !series.write(a.series, profile->dt_s, a.params.gravity_m_s2, error)) {
    std::fprintf(stderr, "stewartctl: motion live: %s\n", error.c_str());
    ok = false;
  }
  // Offboard control ends with another motion command: hold where the descent ended.
  if (failure.empty()) s.request(protocol::make_command(MsgType::hold), c.timeout_ms());
  if (o.json) {
    print_json({{"verb", "motion live"},
                {"result", failure.empty() ? "done" : "stopped"},
                {"failure", failure},
                {"phase", phase_name(cues.phase())},
                {"periods", periods},
                {"cue_periods", cues.cue_steps()},
                {"datagrams", datagrams},
                {"malformed", malformed},
                {"first_malformed", first_malformed},
                {"stale_periods", stale_periods},
                {"limited_share", limited_share},
                {"refused", refused},
                {"frame_gaps", frame_gaps},
                {"tracking",
                 {{"rms_m", tracking.rms_m()},
                  {"max_m", tracking.max_m},
                  {"rms_rad", tracking.rms_rad()},
                  {"max_rad", tracking.max_rad}}},
                {"mode", station::mode_name(t.mode)},
                {"faults", station::fault_names(t.faults)}});
  } else {
    std::printf(
        "motion live: %s; %ld datagrams (%ld refused), %.1f s of cues, %.0f %% of them governed, %.1f s without "
        "input; the platform within %.2f mm RMS (%.2f largest), %.3f deg RMS of its setpoints\n",
        failure.empty() ? "done" : ("STOPPED: " + failure).c_str(), datagrams, malformed,
        static_cast<double>(cues.cue_steps()) * profile->dt_s, 100.0 * limited_share,
        static_cast<double>(stale_periods) * profile->dt_s, tracking.rms_m() * 1e3, tracking.max_m * 1e3,
        tracking.rms_rad() / model::kDegToRad);
  }
  return end_motion(o, c, ok ? kExitOk : kExitFailed);
}

}  // namespace stewart::ctl
