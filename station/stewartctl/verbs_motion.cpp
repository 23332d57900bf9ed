// The verbs that move the platform: arm, disarm, hold, clear, goto, move, run, stream, calibrate.
#include "stewartctl/ctl.hpp"

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "control/reference.hpp"
#include "link/arrival.hpp"
#include "link/goto_command.hpp"
#include "link/stream_feeder.hpp"
#include "link/telemetry_view.hpp"
#include "model/frames.hpp"
#include "model/types.hpp"
#include "runtime/calibration_routine.hpp"
#include "runtime/scenario_ids.hpp"
#include "trajectory/trajectory.hpp"

namespace stewart::ctl {

int verb_simple(const Options& o, MsgType t, const char* verb) {
  Connection c(o);
  int rc = c.open();
  if (rc < 0) rc = c.attach(false);
  if (rc >= 0) return rc;
  return report(o, verb, c.session().request(protocol::make_command(t), c.timeout_ms()));
}

int verb_arm(const Options& o, bool detach) {
  Connection c(o);
  int rc = c.open();
  if (rc < 0) rc = c.attach();
  if (rc >= 0) return rc;
  if (!confirm(o, "arm: the legs are driven to hold the platform where it is")) return kExitFailed;
  const Outcome r = c.session().request(protocol::make_command(MsgType::arm), c.timeout_ms());
  rc = report(o, "arm", r);
  if (rc != kExitOk) return rc;
  if (detach) {
    std::fprintf(stderr, "stewartctl: detached: without a heartbeat the platform stops within its link-loss timeout\n");
    return kExitOk;
  }
  std::fprintf(stderr, "stewartctl: armed and holding; Ctrl-C disarms\n");
  watch_loop(o, c, nullptr, nullptr);
  const Outcome d = c.session().request(protocol::make_command(MsgType::disarm), c.timeout_ms());
  std::fprintf(stderr, "stewartctl: disarm: %s\n", station::describe(d).c_str());
  return d.acked() ? kExitOk : kExitFailed;
}

namespace {

// Sends a goto already made (and confirmed) and waits for the platform to arrive there.
int goto_and_wait(const Options& o, Connection& c, const protocol::Command& g, double time_s, const char* verb) {
  const Outcome r = c.session().request(g, c.timeout_ms());
  if (!r.acked()) return end_motion(o, c, report(o, verb, r));
  station::Arrival arrival(g.pose);
  const bool there =
      c.session().wait_until([&] { return g_interrupted != 0 || arrival.update(c.session().telemetry()); },
                             static_cast<int>((time_s + station::Arrival::kSettle_s) * 1000.0));
  if (g_interrupted != 0) return interrupted(o, c);
  const protocol::Telemetry& t = c.session().telemetry();
  double err_m = 0.0, err_rad = 0.0;
  arrival.error_of(t, err_m, err_rad);
  const json view = station::telemetry_json(t);
  const model::Vec6 user = station::pose_user(t);
  json j{{"verb", verb},
         {"result", "ack"},
         {"arrived", there},
         {"standing_still", arrival.still()},
         {"error_m", err_m},
         {"error_rad", err_rad},
         {"pose", view["pose"]},
         {"pose_user", view["pose_user"]},
         {"target", std::vector<double>(std::begin(g.pose), std::end(g.pose))}};
  if (o.json) {
    print_json(j);
  } else if (there) {
    std::printf("%s: ack; arrived and standing still, %.2f mm / %.3f deg off (x %.1f y %.1f z %.1f mm)\n", verb,
                err_m * 1e3, err_rad / model::kDegToRad, user(0) * 1e3, user(1) * 1e3, user(2) * 1e3);
  } else {
    std::printf(
        "%s: ack; NOT standing still within 2 mm / 0.2 deg in time: %.2f mm / %.3f deg off, %s (x %.1f y %.1f "
        "z %.1f mm)\n",
        verb, err_m * 1e3, err_rad / model::kDegToRad, arrival.still() ? "still" : "moving", user(0) * 1e3,
        user(1) * 1e3, user(2) * 1e3);
  }
  return end_motion(o, c, there ? kExitOk : kExitFailed);
}

// The frames report comes ten times a second (protocol::Frames).
constexpr int kFramesWaitMs = 1000;

void check_goto_time(double time_s) {
  if (!(time_s > 0.0) || time_s > station::kGotoMaxDuration_s) throw UsageError{"--time wants 0 < S <= 600 seconds"};
}

// Six values as a pose: metres, then degrees unless `radians`.
void pose_in_radians(const std::vector<double>& in, bool radians, double (&out)[6]) {
  for (int i = 0; i < 6; ++i) out[i] = i < 3 ? in[i] : (radians ? in[i] : in[i] * model::kDegToRad);
}

}  // namespace

int verb_goto(const Options& o, const std::vector<double>& pose_in, double time_s, bool radians) {
  if (pose_in.size() != 6) throw UsageError{"goto wants X Y Z ROLL PITCH YAW"};
  check_goto_time(time_s);
  double pose[6];
  pose_in_radians(pose_in, radians, pose);
  protocol::Command g{};
  const char* why = nullptr;
  if (!station::make_goto(pose, time_s, g, why)) throw UsageError{why};
  Connection c(o);
  int rc = c.open();
  if (rc < 0) rc = c.attach();
  if (rc >= 0) return rc;
  char what[200];
  std::snprintf(what, sizeof what, "goto x %.1f y %.1f z %.1f mm, roll %.2f pitch %.2f yaw %.2f deg in %.1f s",
                g.pose[0] * 1e3, g.pose[1] * 1e3, g.pose[2] * 1e3, g.pose[3] / model::kDegToRad,
                g.pose[4] / model::kDegToRad, g.pose[5] / model::kDegToRad, time_s);
  if (!confirm(o, what)) return kExitFailed;
  rc = ensure_armed(o, c);
  if (rc >= 0) return rc;
  return goto_and_wait(o, c, g, time_s, "goto");
}

int verb_move(const Options& o, const std::vector<double>& delta_in, bool tool, double time_s, bool radians) {
  if (delta_in.size() != 6) throw UsageError{"move wants DX DY DZ DROLL DPITCH DYAW"};
  check_goto_time(time_s);
  double delta[6];
  pose_in_radians(delta_in, radians, delta);
  for (double v : delta) {
    if (!std::isfinite(v)) throw UsageError{"move: a value that is not finite"};
  }
  Connection c(o);
  int rc = c.open();
  if (rc < 0) rc = c.attach();
  if (rc >= 0) return rc;
  rc = ensure_armed(o, c);
  if (rc >= 0) return rc;
  // The frames come in their own report: a move waits for it rather than take the defaults.
  if (!c.session().wait_until([&] { return g_interrupted != 0 || c.session().have_frames(); }, kFramesWaitMs) ||
      g_interrupted != 0) {
    std::fprintf(stderr, "stewartctl: move: no frames report from the platform in %d ms: nothing sent\n",
                 kFramesWaitMs);
    return end_motion(o, c, kExitFailed);
  }
  // From where the platform is told to be (the reference), not where it is: moves add up to
  // their sum, whatever the tracking error at each.
  const protocol::Telemetry& t = c.session().telemetry();
  const model::UserFrames frames(station::frames_of(t));
  model::Vec6 reference, step;
  for (int i = 0; i < 6; ++i) {
    reference(i) = t.reference[i];
    step(i) = delta[i];
  }
  const model::Vec6 target =
      model::relative_move(frames.to_user(reference), step, tool ? model::MoveFrame::tool : model::MoveFrame::work);
  double pose[6];
  for (int i = 0; i < 6; ++i) pose[i] = target(i);
  protocol::Command g{};
  const char* why = nullptr;
  if (!station::make_goto(pose, time_s, g, why)) throw UsageError{why};
  char what[240];
  std::snprintf(what, sizeof what,
                "move in the %s frame by x %.1f y %.1f z %.1f mm, roll %.2f pitch %.2f yaw %.2f deg: to x %.1f y %.1f "
                "z %.1f mm, roll %.2f pitch %.2f yaw %.2f deg in %.1f s",
                tool ? "tool" : "work", delta[0] * 1e3, delta[1] * 1e3, delta[2] * 1e3, delta[3] / model::kDegToRad,
                delta[4] / model::kDegToRad, delta[5] / model::kDegToRad, pose[0] * 1e3, pose[1] * 1e3, pose[2] * 1e3,
                pose[3] / model::kDegToRad, pose[4] / model::kDegToRad, pose[5] / model::kDegToRad, time_s);
  if (!confirm(o, what)) return kExitFailed;
  return goto_and_wait(o, c, g, time_s, "move");
}

int verb_run(const Options& o, const std::string& name, double for_s) {
  control::Scenario s;
  if (!control::parse_scenario(name.c_str(), s) || s == control::Scenario::stream) {
    throw UsageError{"unknown scenario '" + name + "' (hold, step, sine, sine-paper)"};
  }
  Connection c(o);
  int rc = c.open();
  if (rc < 0) rc = c.attach();
  if (rc >= 0) return rc;
  control::ReferenceGenerator gen;
  gen.start(s, model::home_pose(c.profile().geometry));
  const double duration_s = gen.duration_s();
  if (!confirm(o, "run " + name +
                      (std::isfinite(duration_s) ? " (" + std::to_string(duration_s).substr(0, 5) + " s)" : ""))) {
    return kExitFailed;
  }
  rc = ensure_armed(o, c);
  if (rc >= 0) return rc;
  protocol::Command r = protocol::make_command(MsgType::run_scenario);
  r.scenario = static_cast<std::uint8_t>(runtime::scenario_id(s));
  const Outcome a = c.session().request(r, c.timeout_ms());
  if (!a.acked()) return end_motion(o, c, report(o, "run", a));
  const std::uint32_t t0 = c.session().telemetry().time_ms;
  if (!o.json) std::fprintf(stderr, "run %s: ack; Ctrl-C disarms\n", name.c_str());
  double run_s = std::isfinite(duration_s) ? duration_s : 0.0;
  if (for_s > 0.0) run_s = std::isfinite(duration_s) ? std::fmin(for_s, duration_s) : for_s;
  c.session().wait_until(
      [&] {
        return g_interrupted != 0 || (c.session().telemetry().time_ms - t0) * 1e-3 >= run_s ||
               mode_of(c.session()) != runtime::Mode::run;
      },
      static_cast<int>((run_s + 5.0) * 1000.0));
  if (g_interrupted != 0) return interrupted(o, c);
  const protocol::Telemetry& t = c.session().telemetry();
  const bool ran = t.mode == static_cast<std::uint8_t>(runtime::Mode::run);
  if (o.json) {
    print_json({{"verb", "run"},
                {"result", ran ? "ack" : "stopped"},
                {"scenario", name},
                {"mode", station::mode_name(t.mode)},
                {"faults", station::fault_names(t.faults)}});
  } else {
    std::printf("run %s: %s after %.1f s\n", name.c_str(), ran ? "done" : "STOPPED", (t.time_ms - t0) * 1e-3);
  }
  return end_motion(o, c, ran ? kExitOk : kExitFailed);
}

int verb_stream(const Options& o, const std::string& file, double smoothing) {
  scenarios::Trajectory traj;
  scenarios::TrajectoryError err;
  if (!traj.load(file, smoothing, err)) {
    throw UsageError{file + (err.line > 0 ? ":" + std::to_string(err.line) : "") + ": " + err.message};
  }
  Connection c(o);
  int rc = c.open();
  if (rc < 0) rc = c.attach();
  if (rc >= 0) return rc;
  const double length_s = traj.end_s() - traj.start_s();
  if (!confirm(o, "stream " + file + " (" + std::to_string(traj.rows()) + " rows, " +
                      std::to_string(length_s).substr(0, 5) + " s)")) {
    return kExitFailed;
  }
  rc = ensure_armed(o, c);
  if (rc >= 0) return rc;
  station::StreamFeeder feeder(traj);
  station::StreamFeeder::State state = station::StreamFeeder::State::feeding;
  // Bounded: the feeder is done once the firmware's time has passed the end of the file
  // by its settle time.
  while (g_interrupted == 0 && state == station::StreamFeeder::State::feeding) {
    state = feeder.step(c.session(), c.timeout_ms());
    c.session().poll(feeder.sent() == 0 ? 0 : 10);
  }
  if (g_interrupted != 0) return interrupted(o, c);
  if (state == station::StreamFeeder::State::failed) {
    std::fprintf(stderr, "stream: %s\n", feeder.failure().c_str());
    return end_motion(o, c, kExitFailed);
  }
  const bool ran = state == station::StreamFeeder::State::done;
  if (o.json) {
    print_json({{"verb", "stream"},
                {"result", ran ? "ack" : "stopped"},
                {"points", feeder.sent()},
                {"queue_full_retries", feeder.retries()}});
  } else {
    std::printf("stream: %s; %u points sent (%u retried on a full queue)\n", ran ? "done" : "STOPPED", feeder.sent(),
                feeder.retries());
  }
  return end_motion(o, c, ran ? kExitOk : kExitFailed);
}

int verb_calibrate(const Options& o, bool save) {
  Connection c(o);
  int rc = c.open();
  if (rc < 0) rc = c.attach();
  if (rc >= 0) return rc;
  if (!confirm(o, "calibrate: every leg is driven to both ends of its stroke, slowly, then home (about 40 s)"))
    return kExitFailed;
  protocol::Command cal = protocol::make_command(MsgType::calibrate);
  cal.calibrate_flags = save ? protocol::kCalibrateSave : 0;
  const Outcome a = c.session().request(cal, c.timeout_ms());
  if (!a.acked()) return report(o, "calibrate", a);
  using runtime::CalPhase;
  std::uint8_t last_phase = 0xFF;
  // The telemetry of the last run (passed, IDLE) may still be the latest when the ack comes:
  // the end counts only once this run has been seen (or, if never, after a second).
  bool seen_running = false;
  int polls = 0;
  const auto finished = [&] {
    const std::uint8_t p = c.session().telemetry().cal_phase;
    const bool calibrating = mode_of(c.session()) == runtime::Mode::calibrate;
    seen_running = seen_running || calibrating;
    return (p == static_cast<std::uint8_t>(CalPhase::passed) || p == static_cast<std::uint8_t>(CalPhase::failed) ||
            p == static_cast<std::uint8_t>(CalPhase::aborted)) &&
           !calibrating && (seen_running || polls >= 10);
  };
  // Bounded by the routine's own time-outs: three minutes is more than its three phases at
  // their time-outs (2 min 15 s).
  for (; polls < 1800 && g_interrupted == 0 && !finished(); ++polls) {
    c.session().wait_until([] { return g_interrupted != 0; }, 100);
    const std::uint8_t p = c.session().telemetry().cal_phase;
    if (p != last_phase) {
      last_phase = p;
      if (o.json) {
        print_json({{"verb", "calibrate"}, {"phase", runtime::to_string(static_cast<CalPhase>(p))}});
      } else {
        std::printf("calibrate: %s\n", runtime::to_string(static_cast<CalPhase>(p)));
      }
      std::fflush(stdout);
    }
  }
  if (g_interrupted != 0) return interrupted(o, c);
  c.session().poll(50);
  // A pass is saved by the platform's shell a moment later (a file, a flash slot).
  if (save && c.session().telemetry().cal_phase == static_cast<std::uint8_t>(CalPhase::passed)) {
    c.session().wait_until([&] { return c.session().telemetry().params_unsaved == 0 || g_interrupted != 0; },
                           c.timeout_ms() * 3);
  }
  const protocol::Telemetry& t = c.session().telemetry();
  const bool passed = t.cal_phase == static_cast<std::uint8_t>(CalPhase::passed) &&
                      t.cal_reason != static_cast<std::uint8_t>(runtime::CalReason::storage_failed);
  const json tj = station::telemetry_json(t)["calibration"];
  if (o.json) {
    json j = tj;
    j["verb"] = "calibrate";
    j["result"] = passed ? "passed" : "failed";
    j["saved"] = save && passed && t.params_unsaved == 0;
    print_json(j);
  } else {
    std::printf(
        "calibrate: %s%s\n", runtime::to_string(static_cast<CalPhase>(t.cal_phase)),
        t.cal_reason != 0
            ? (std::string(" (") + runtime::to_string(static_cast<runtime::CalReason>(t.cal_reason)) + ")").c_str()
            : "");
    std::printf("  leg  retracted  extended  span   result\n");
    for (int i = 0; i < 6; ++i) {
      std::printf("  %d    %5u      %5u    %5d  %s\n", i + 1, t.cal_retracted[i], t.cal_extended[i],
                  static_cast<int>(t.cal_extended[i]) - static_cast<int>(t.cal_retracted[i]),
                  runtime::to_string(static_cast<runtime::CalLegResult>(t.cal_result[i])));
    }
    if (passed)
      std::printf("  %s\n", save ? (t.params_unsaved == 0 ? "saved" : "applied, the save is pending")
                                 : "applied, not saved (param save keeps it)");
  }
  return passed ? kExitOk : kExitFailed;
}

}  // namespace stewart::ctl
