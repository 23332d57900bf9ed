// Recordings: the link to an MCAP file, and a recording played back into the status screen.
#include "stewartctl/ctl.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include "link/plugin_names.hpp"
#include "link/telemetry_view.hpp"
#include "protocol/link_frame.hpp"
#include "protocol/link_messages.hpp"
#include "record/recorded_telemetry.hpp"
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

int verb_export(const Options& o, const std::string& file, const std::string& csv_path) {
  record::RecordedTelemetry rec;
  std::string error;
  if (!record::read_recorded_telemetry(file, rec, error)) {
    std::fprintf(stderr, "stewartctl: %s\n", error.c_str());
    return kExitFailed;
  }
  FILE* out = csv_path == "-" ? stdout : std::fopen(csv_path.c_str(), "w");
  if (out == nullptr) {
    std::fprintf(stderr, "stewartctl: %s: %s\n", csv_path.c_str(), std::strerror(errno));
    return kExitFailed;
  }
  // The column names of stewart_sim's run.csv where they mean the same (est_*, ref_*), so
  // that a tool reads a simulation and a recording alike.
  static const char* const kAxes[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
  std::fprintf(out, "t,mode,controller,estimator,scenario,faults");
  for (const char* prefix : {"est", "ref"}) {
    for (const char* a : kAxes) std::fprintf(out, ",%s_%s", prefix, a);
    for (const char* a : kAxes) std::fprintf(out, ",%s_%s_rate", prefix, a);
  }
  for (const char* col : {"leg%d_meas", "duty%d", "force%d"}) {
    for (int i = 0; i < 6; ++i) {
      std::fputc(',', out);
      std::fprintf(out, col, i);
    }
  }
  std::fputc('\n', out);
  const std::uint64_t frames = rec.frames.size(), others = rec.other_messages;
  for (const protocol::Telemetry& t : rec.frames) {
    std::fprintf(out, "%.3f,%s,%s,%s,%s,%u", t.time_ms * 1e-3, station::mode_name(t.mode),
                 station::controller_name(t.controller), station::estimator_name(t.estimator),
                 station::scenario_name(t.scenario), t.faults);
    for (const float v : t.estimate) std::fprintf(out, ",%.9g", static_cast<double>(v));
    for (const float v : t.reference) std::fprintf(out, ",%.9g", static_cast<double>(v));
    for (const float v : t.legs_m) std::fprintf(out, ",%.9g", static_cast<double>(v));
    for (const std::int16_t v : t.duty_q15) std::fprintf(out, ",%.6f", v / 32768.0);
    for (const float v : t.force_n) std::fprintf(out, ",%.9g", static_cast<double>(v));
    std::fputc('\n', out);
  }
  const bool written = std::ferror(out) == 0 && (out == stdout || std::fclose(out) == 0);
  const protocol::LinkCounters& c = rec.counters;
  if (o.json) {
    print_json({{"verb", "export"},
                {"result", written ? "ack" : "failed"},
                {"file", csv_path},
                {"telemetry", frames},
                {"other_messages", others},
                {"crc_errors", c.crc_errors}});
  } else {
    std::fprintf(stderr, "stewartctl: %llu telemetry frames of %s into %s (%llu other messages, %u CRC errors)\n",
                 static_cast<unsigned long long>(frames), file.c_str(), csv_path.c_str(),
                 static_cast<unsigned long long>(others), c.crc_errors);
  }
  if (!written) {
    std::fprintf(stderr, "stewartctl: %s: could not be written\n", csv_path.c_str());
    return kExitFailed;
  }
  return frames > 0 ? kExitOk : kExitFailed;
}

}  // namespace stewart::ctl
