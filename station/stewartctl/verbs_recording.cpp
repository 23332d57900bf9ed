// Recordings: the link to an MCAP file, and a recording played back into the status screen.
#include "stewartctl/ctl.hpp"

#include <cstdio>
#include <string>

#include "link/telemetry_view.hpp"
#include "record/replay_transport.hpp"

namespace stewart::ctl {

namespace {

struct RecordStop {
  std::int64_t end_ns;
};

}  // namespace

int verb_record(Options o, const std::string& file, double duration_s) {
  if (!o.record.empty() && o.record != file) throw UsageError{"record FILE and --record name two files"};
  o.record = file;
  Connection c(o);
  int rc = c.open();
  if (rc < 0) rc = c.attach();
  if (rc >= 0) return rc;
  if (!o.json) std::fprintf(stderr, "stewartctl: recording to %s; Ctrl-C stops\n", file.c_str());
  RecordStop stop{duration_s > 0 ? station::host_now_ns() + static_cast<std::int64_t>(duration_s * 1e9) : 0};
  watch_loop(
      o, c,
      [](void* ctx) {
        const auto* s = static_cast<RecordStop*>(ctx);
        return s->end_ns != 0 && station::host_now_ns() >= s->end_ns;
      },
      &stop);
  const std::uint64_t messages = c.recorded();
  const bool ok = c.close_recording();
  const station::LinkHealth& h = c.session().health();
  if (o.json) {
    print_json({{"verb", "record"},
                {"result", ok ? "ack" : "failed"},
                {"file", file},
                {"messages", messages},
                {"telemetry", h.telemetry},
                {"telemetry_lost", h.telemetry_lost}});
  }
  return ok ? kExitOk : kExitFailed;
}

int verb_replay(const Options& o, const std::string& file, double speed) {
  record::ReplayTransport replay;
  if (!replay.open(file, speed)) {
    std::fprintf(stderr, "stewartctl: %s\n", replay.error().c_str());
    return kExitFailed;
  }
  station::LinkSession session(replay, nullptr);
  const params::Profile* profile = params::find_profile(o.profile.c_str());
  if (profile == nullptr) throw UsageError{"unknown profile '" + o.profile + "' (paper or default)"};
  station::LiveOutputs live(*profile);
  if (!open_live_outputs(o, live, session)) return kExitFailed;
  if (!o.json)
    std::fprintf(stderr, "stewartctl: replaying %s (%.1f s at %gx); Ctrl-C stops\n", file.c_str(), replay.duration_s(),
                 speed);
  station::StatusView view{replay.name(), false, isatty(STDOUT_FILENO) != 0};
  while (g_interrupted == 0 && !replay.finished()) {
    session.wait_until([] { return g_interrupted != 0; }, kWatchRefreshMs);
    if (o.json) {
      if (session.have_telemetry())
        print_json({{"verb", "replay"}, {"telemetry", station::telemetry_json(session.telemetry())}});
    } else {
      std::printf("\033[H\033[2J%s(replay, Ctrl-C to stop)\n", station::status_text(session, view).c_str());
    }
    std::fflush(stdout);
  }
  const station::LinkHealth& h = session.health();
  if (o.json) {
    print_json(
        {{"verb", "replay"}, {"result", "ack"}, {"telemetry", h.telemetry}, {"crc_errors", h.frames.crc_errors}});
  } else {
    std::fprintf(stderr, "stewartctl: replayed %u telemetry frames\n", h.telemetry);
  }
  return kExitOk;
}

}  // namespace stewart::ctl
