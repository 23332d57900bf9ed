// What every verb answers with: words or JSON, the question before a motion, arming and
// disarming, the status screen.
#include "stewartctl/ctl.hpp"

#include <unistd.h>
#include <cstdio>
#include <iostream>

#include "link/telemetry_view.hpp"

namespace stewart::ctl {

volatile sig_atomic_t g_interrupted = 0;

void print_json(const json& j) { std::printf("%s\n", j.dump().c_str()); }

runtime::Mode mode_of(const station::LinkSession& s) { return static_cast<runtime::Mode>(s.telemetry().mode); }

// Prints the outcome of one command; returns its exit status.
int report(const Options& o, const char* verb, const Outcome& r, json extra) {
  if (o.json) {
    extra["verb"] = verb;
    extra["result"] = r.acked() ? "ack" : r.kind == Outcome::Kind::nack ? "nack" : "timeout";
    if (r.kind == Outcome::Kind::nack) {
      extra["reason"] = protocol::to_string(r.reason);
      extra["meaning"] = protocol::meaning(r.reason);
    }
    if (r.rtt_ms >= 0) extra["rtt_ms"] = r.rtt_ms;
    print_json(extra);
  } else {
    std::fprintf(r.acked() ? stdout : stderr, "%s: %s\n", verb, station::describe(r).c_str());
  }
  return r.acked() ? kExitOk : kExitFailed;
}

bool confirm(const Options& o, const std::string& what) {
  if (o.yes) return true;
  if (isatty(STDIN_FILENO) == 0) {
    throw UsageError{what + ": this moves the platform; give --yes to confirm when not at a terminal"};
  }
  std::fprintf(stderr, "%s\nThe platform will move. Is the area clear? [y/N] ", what.c_str());
  std::string answer;
  if (!std::getline(std::cin, answer)) return false;
  return answer == "y" || answer == "Y" || answer == "yes";
}

// Ctrl-C during a motion: disarm, and say so.
int interrupted(const Options& o, Connection& c) {
  const Outcome r = c.session().request(protocol::make_command(MsgType::disarm), c.timeout_ms());
  std::fprintf(stderr, "stewartctl: interrupted: disarm %s\n", station::describe(r).c_str());
  if (o.json) print_json({{"result", "interrupted"}, {"disarm", r.acked() ? "ack" : station::describe(r)}});
  return kExitFailed;
}

// Arms from IDLE for a motion; leaves RUN as it is. -1 when armed, else an exit status.
int ensure_armed(const Options& o, Connection& c) {
  runtime::Mode m = mode_of(c.session());
  if (m == runtime::Mode::boot || m == runtime::Mode::init) {
    // After boot or a calibration the estimator learns the gyro's bias first (the platform
    // must be still); IDLE follows by itself.
    if (!o.json)
      std::fprintf(stderr, "stewartctl: waiting for the estimator to initialise (%s)\n", runtime::to_string(m));
    c.session().wait_until(
        [&] {
          const runtime::Mode now = mode_of(c.session());
          return g_interrupted != 0 || (now != runtime::Mode::boot && now != runtime::Mode::init);
        },
        kInitWait_ms);
    m = mode_of(c.session());
  }
  if (m == runtime::Mode::run) return -1;
  if (m != runtime::Mode::idle) {
    std::fprintf(stderr, "stewartctl: the platform is in %s: it must be IDLE to arm%s\n", runtime::to_string(m),
                 m == runtime::Mode::fault ? " (stewartctl status shows the faults; clear them first)" : "");
    return kExitFailed;
  }
  const Outcome r = c.session().request(protocol::make_command(MsgType::arm), c.timeout_ms());
  if (!r.acked()) return report(o, "arm", r);
  if (!c.session().wait_until([&] { return mode_of(c.session()) == runtime::Mode::run; }, c.timeout_ms())) {
    std::fprintf(stderr, "stewartctl: armed, but telemetry does not show RUN\n");
    return kExitFailed;
  }
  return -1;
}

// The end of a motion: disarm, or (--stay) hold and keep the heartbeat until Ctrl-C.
int end_motion(const Options& o, Connection& c, int status) {
  if (o.stay && status == kExitOk) {
    std::fprintf(stderr, "stewartctl: holding; Ctrl-C disarms\n");
    c.session().wait_until([] { return g_interrupted != 0; }, 1 << 30);
  }
  const Outcome r = c.session().request(protocol::make_command(MsgType::disarm), c.timeout_ms());
  if (!o.json) std::fprintf(stderr, "stewartctl: disarm: %s\n", station::describe(r).c_str());
  return r.acked() ? status : kExitFailed;
}

void watch_loop(const Options& o, Connection& c, bool (*done)(void*), void* ctx) {
  station::StatusView view{c.name(), true, isatty(STDOUT_FILENO) != 0};
  while (g_interrupted == 0 && (done == nullptr || !done(ctx))) {
    c.session().wait_until([] { return g_interrupted != 0; }, kWatchRefreshMs);
    if (o.json) {
      json j{{"verb", "watch"}, {"link", station::health_json(c.session())}};
      if (c.session().have_telemetry()) j["telemetry"] = station::telemetry_json(c.session().telemetry());
      if (c.session().have_timing()) j["timing"] = station::timing_json(c.session().timing());
      print_json(j);
    } else {
      std::printf("\033[H\033[2J%s(Ctrl-C to stop)\n", station::status_text(c.session(), view).c_str());
    }
    std::fflush(stdout);
  }
}

}  // namespace stewart::ctl
