// stewart_model: the platform model from the command line, for people calibrating and
// checking a platform and for scripts. JSON on stdout; errors on stderr, non-zero exit.
//
//   stewart_model [--profile paper|default] COMMAND ARGS...
//   ik X Y Z ROLL PITCH YAW                 -> {"legs_m":[6],"jacobian":[[6]x6]}
//   fk S1..S6 [--guess X Y Z ROLL PITCH YAW] -> {"pose":[6],"converged":b,"iterations":n,
//                                               "residual_m":r,"status":s}   (exit 1 if not converged)
//   lqr [--design continuous|discrete]      -> {"K":[[12]x6],"design":..,"iterations":n,"residual":r}
//   dynamics X Y Z ROLL PITCH YAW VX VY VZ WX WY WZ
//                                           -> {"M":[[6]x6],"C_nu":[6],"G":[6],"H":[[6]x6]}
//   trajectory FILE.csv [--smoothing L]     -> {"rows":n,"start_s":a,"end_s":b,"max_rate":[6],...}
//   imu-decode FILE [--format hfi-a9|witmotion]
//                                           -> one JSON line per frame, then
//                                              {"frames":n,"crc_errors":n,"bytes_skipped":n}
//   link-decode FILE                        -> one JSON line per link message (commands, replies,
//                                              telemetry; undecodable ones with the reason),
//                                              then {"frames":n,"crc_errors":n,"malformed":n,
//                                              "oversized":n,"undecodable":n}
// Units: m, rad, s; the twist of `dynamics` has omega in {B}.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "apps/cli_conventions.hpp"
#include "apps/parse_number.hpp"
#include "apps/json.hpp"
#include "control/lqr.hpp"
#include "model/dynamics.hpp"
#include "model/forward_kinematics.hpp"
#include "model/kinematics.hpp"
#include "params/profile.hpp"
#include "protocol/hfi_a9.hpp"
#include "protocol/link_frame.hpp"
#include "protocol/link_messages.hpp"
#include "protocol/signed_command.hpp"
#include "params/param_table.hpp"
#include "runtime/param_store.hpp"
#include "runtime/calibration_routine.hpp"
#include "runtime/faults.hpp"
#include "runtime/firmware.hpp"
#include "runtime/scenario_ids.hpp"
#include "protocol/witmotion.hpp"
#include "scenarios/trajectory.hpp"

namespace {

using namespace stewart;

int fail(const std::string& msg) {
  std::fprintf(stderr, "stewart_model: %s\n(stewart_model --help lists the commands)\n", msg.c_str());
  return apps::kExitUsage;
}

// Reads `n` numbers from args[at..]; on error names the offending argument.
bool numbers(const std::vector<std::string>& args, std::size_t at, int n, double* out, std::string& err) {
  if (args.size() < at + static_cast<std::size_t>(n)) {
    err = "expected " + std::to_string(n) + " numbers, got " + std::to_string(args.size() - at);
    return false;
  }
  for (int k = 0; k < n; ++k) {
    const std::string& a = args[at + static_cast<std::size_t>(k)];
    if (!apps::parse_number(a, out[k])) {
      err = "'" + a + "' is not a finite number";
      return false;
    }
  }
  return true;
}

model::Vec6 vec6(const double* v) {
  model::Vec6 x;
  x << v[0], v[1], v[2], v[3], v[4], v[5];
  return x;
}

void emit(const apps::Json& j) { std::printf("%s\n", j.str().c_str()); }

int cmd_ik(const params::Profile& p, const std::vector<std::string>& a) {
  double v[6];
  std::string err;
  if (!numbers(a, 0, 6, v, err) || a.size() != 6) return fail("ik: " + (err.empty() ? "expected 6 numbers" : err));
  model::Legs legs;
  model::inverse_kinematics(model::make_geometry(p.geometry), vec6(v), legs);
  apps::Json j;
  j.begin_object().key("legs_m").vector(legs.length_m).key("jacobian").matrix(legs.jacobian).end_object();
  emit(j);
  return 0;
}

int cmd_fk(const params::Profile& p, const std::vector<std::string>& a) {
  double s[6];
  std::string err;
  if (!numbers(a, 0, 6, s, err)) return fail("fk: " + err);
  model::Vec6 guess = model::home_pose(p.geometry);
  if (a.size() > 6) {
    double g[6];
    if (a[6] != "--guess" || !numbers(a, 7, 6, g, err) || a.size() != 13) {
      return fail("fk: after the six lengths only --guess X Y Z ROLL PITCH YAW" + (err.empty() ? "" : ": " + err));
    }
    guess = vec6(g);
  }
  const model::FkResult r = model::forward_kinematics(model::make_geometry(p.geometry), p.fk, vec6(s), guess);
  apps::Json j;
  j.begin_object()
      .key("pose").vector(r.pose)
      .key("converged").boolean(r.converged())
      .key("iterations").integer(r.iterations)
      .key("residual_m").number(r.residual_m)
      .key("status").string(model::to_string(r.status))
      .end_object();
  emit(j);
  return r.converged() ? 0 : 1;
}

int cmd_lqr(const params::Profile& p, const std::vector<std::string>& a) {
  control::LqrKind kind = control::LqrKind::profile;
  if (!a.empty()) {
    if (a.size() != 2 || a[0] != "--design") return fail("lqr: only --design continuous|discrete");
    if (a[1] == "continuous") {
      kind = control::LqrKind::continuous;
    } else if (a[1] == "discrete") {
      kind = control::LqrKind::discrete;
    } else {
      return fail("lqr: --design is continuous or discrete, not '" + a[1] + "'");
    }
  }
  const control::LqrDesign d = control::design_lqr(p, kind);
  if (!d.ok()) return fail("lqr: the Riccati solver did not converge");
  apps::Json j;
  j.begin_object()
      .key("K").matrix(d.K)
      .key("design").string(d.discrete ? "discrete" : "continuous")
      .key("iterations").integer(d.iterations)
      .key("residual").number(d.residual)
      .end_object();
  emit(j);
  return 0;
}

int cmd_dynamics(const params::Profile& p, const std::vector<std::string>& a) {
  double v[12];
  std::string err;
  if (!numbers(a, 0, 12, v, err) || a.size() != 12) return fail("dynamics: " + (err.empty() ? "expected 12 numbers" : err));
  const model::DynamicsModel m = model::make_dynamics_model(p);
  model::Legs legs;
  model::inverse_kinematics(m.geometry, vec6(v), legs);
  model::Dynamics d;
  model::compute_dynamics(m, vec6(v + 6), legs, d);
  apps::Json j;
  j.begin_object().key("M").matrix(d.M).key("C_nu").vector(d.C_nu).key("G").vector(d.G).key("H").matrix(d.H).end_object();
  emit(j);
  return 0;
}

int cmd_trajectory(const std::vector<std::string>& a) {
  if (a.empty()) return fail("trajectory: expected FILE.csv");
  double smoothing = 0.0;
  if (a.size() > 1) {
    if (a.size() != 3 || a[1] != "--smoothing" || !apps::parse_number(a[2], smoothing) || smoothing < 0) {
      return fail("trajectory: after the file only --smoothing LAMBDA (>= 0)");
    }
  }
  scenarios::Trajectory t;
  scenarios::TrajectoryError err;
  if (!t.load(a[0], smoothing, err)) {
    std::fprintf(stderr, "stewart_model: %s:%d: %s\n", a[0].c_str(), err.line, err.message.c_str());
    return 1;
  }
  // Extremes of the smoothed rates and accelerations at 1 kHz, for a quick sanity check.
  model::Vec6 max_rate = model::Vec6::Zero(), max_accel = model::Vec6::Zero();
  for (double s = t.start_s(); s <= t.end_s(); s += 1e-3) {
    const control::Reference r = t.sample(s);
    max_rate = max_rate.cwiseMax(r.qdot.cwiseAbs());
    max_accel = max_accel.cwiseMax(r.qddot.cwiseAbs());
  }
  apps::Json j;
  j.begin_object()
      .key("rows").integer(static_cast<long long>(t.rows()))
      .key("start_s").number(t.start_s())
      .key("end_s").number(t.end_s())
      .key("max_rate").vector(max_rate)
      .key("max_accel").vector(max_accel)
      .end_object();
  emit(j);
  return 0;
}

bool read_file(const std::string& path, std::vector<std::uint8_t>& out) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return false;
  std::uint8_t buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out.insert(out.end(), buf, buf + n);
  const bool ok = std::ferror(f) == 0;
  std::fclose(f);
  return ok;
}

template <int N>
apps::Json& floats(apps::Json& j, const float* v) {
  j.begin_array();
  for (int i = 0; i < N; ++i) j.number(static_cast<double>(v[i]));
  return j.end_array();
}

int cmd_imu_decode(const std::vector<std::string>& a) {
  if (a.empty()) return fail("imu-decode: expected FILE");
  std::string format = "hfi-a9";
  if (a.size() > 1) {
    if (a.size() != 3 || a[1] != "--format" || (a[2] != "hfi-a9" && a[2] != "witmotion")) {
      return fail("imu-decode: after the file only --format hfi-a9|witmotion");
    }
    format = a[2];
  }
  std::vector<std::uint8_t> bytes;
  if (!read_file(a[0], bytes)) return fail("imu-decode: cannot read '" + a[0] + "'");
  apps::Json summary;
  if (format == "hfi-a9") {
    protocol::HfiA9Decoder d;
    d.feed(bytes.data(), bytes.size(), [](const protocol::HfiFrame& f) {
      apps::Json j;
      j.begin_object();
      if (f.type == protocol::HfiFrame::Type::gyro_accel_mag) {
        j.key("type").string("gyro_accel_mag").key("stamp").integer(f.stamp);
        floats<3>(j.key("gyro_rad_s"), f.value);
        floats<3>(j.key("accel_g"), f.value + 3);
        floats<3>(j.key("mag"), f.value + 6);
      } else {
        j.key("type").string("euler").key("stamp").integer(f.stamp);
        floats<3>(j.key("euler_deg"), f.value);
      }
      emit(j.end_object());
    });
    summary.begin_object()
        .key("frames").integer(d.counters().frames)
        .key("crc_errors").integer(d.counters().crc_errors)
        .key("bytes_skipped").integer(d.counters().bytes_skipped)
        .end_object();
  } else {
    protocol::WitMotionDecoder d;
    d.feed(bytes.data(), bytes.size(), [](const protocol::WitPacket& p) {
      apps::Json j;
      j.begin_object();
      switch (p.type) {
        case protocol::WitPacket::Type::accel:
          floats<3>(j.key("type").string("accel").key("g"), p.value).key("temp_c").number(p.temp_c);
          break;
        case protocol::WitPacket::Type::gyro:
          floats<3>(j.key("type").string("gyro").key("deg_s"), p.value).key("temp_c").number(p.temp_c);
          break;
        case protocol::WitPacket::Type::angle:
          floats<3>(j.key("type").string("angle").key("deg"), p.value);
          break;
      }
      emit(j.end_object());
    });
    summary.begin_object()
        .key("frames").integer(d.counters().packets)
        .key("crc_errors").integer(d.counters().checksum_errors)
        .key("bytes_skipped").integer(d.counters().bytes_skipped)
        .key("unknown_types").integer(d.counters().unknown_types)
        .end_object();
  }
  emit(summary);
  return 0;
}

const char* controller_name(std::uint8_t id) {
  switch (static_cast<protocol::ControllerId>(id)) {
    case protocol::ControllerId::fl_lqr: return "fl-lqr";
    case protocol::ControllerId::kinematic: return "kinematic";
  }
  return "unknown";
}

const char* scenario_name(std::uint8_t id) {
  control::Scenario s;
  return runtime::scenario_from_id(id, s) ? control::to_string(s) : "unknown";
}

const char* mode_name(std::uint8_t m) {
  return m <= static_cast<std::uint8_t>(runtime::Mode::calibrate) ? runtime::to_string(static_cast<runtime::Mode>(m))
                                                              : "unknown";
}

// `trailer`: the signature of a signed command (nullptr for an unsigned one); the tag is
// not checked here (no key), only shown to be there.
void emit_command(const protocol::Command& c, const std::uint8_t* trailer) {
  apps::Json j;
  j.begin_object().key("type").string(protocol::to_string(c.type)).key("seq").integer(c.seq);
  if (trailer != nullptr) {
    long long stamp = 0;
    for (int i = 5; i >= 0; --i) stamp = (stamp << 8) | trailer[2 + i];
    j.key("signed").begin_object().key("key_id").integer(trailer[0]).key("sender").integer(trailer[1]);
    j.key("stamp").integer(stamp).end_object();
  }
  switch (c.type) {
    case protocol::MsgType::goto_pose:
      floats<6>(j.key("pose"), c.pose).key("duration_ms").integer(c.duration_ms);
      break;
    case protocol::MsgType::stream_point:
      j.key("t_ms").integer(c.t_ms);
      floats<6>(j.key("pose"), c.pose);
      floats<6>(j.key("rate"), c.rate);
      floats<6>(j.key("accel"), c.accel);
      break;
    case protocol::MsgType::run_scenario: j.key("scenario").string(scenario_name(c.scenario)); break;
    case protocol::MsgType::select_controller:
      j.key("controller").string(controller_name(c.controller));
      break;
    case protocol::MsgType::param_list:
      j.key("first").integer(c.param_first).key("count").integer(c.param_count);
      break;
    case protocol::MsgType::param_get:
    case protocol::MsgType::param_reset: j.key("id").integer(c.param_id); break;
    case protocol::MsgType::param_set: j.key("id").integer(c.param_id).key("value").number(c.param_value); break;
    case protocol::MsgType::calibrate:
      j.key("save").boolean((c.calibrate_flags & protocol::kCalibrateSave) != 0);
      break;
    default: break;
  }
  emit(j.end_object());
}

void emit_param_value(const protocol::ParamValue& v) {
  apps::Json j;
  const params::ParamInfo* row = params::find_param(v.id);
  j.begin_object().key("type").string("param_value").key("seq").integer(v.seq).key("command_seq").integer(v.command_seq);
  j.key("id").integer(v.id).key("name").string(row != nullptr ? row->name : "unknown");
  j.key("value").number(v.value).key("modified").boolean(v.modified != 0);
  emit(j.end_object());
}

void emit_param_page(const protocol::ParamPage& g) {
  apps::Json j;
  j.begin_object().key("type").string("param_page").key("seq").integer(g.seq).key("command_seq").integer(g.command_seq);
  j.key("total").integer(g.total).key("first").integer(g.first).key("entries").begin_array();
  for (int k = 0; k < g.count; ++k) {
    const protocol::ParamEntry& e = g.entry[k];
    j.begin_object().key("id").integer(e.id).key("name").string(e.name).key("unit").string(e.unit);
    j.key("value").number(e.value).key("default").number(e.default_value).key("min").number(e.min);
    j.key("max").number(e.max).key("modified").boolean(e.modified != 0).end_object();
  }
  j.end_array();
  emit(j.end_object());
}

void emit_reply(const protocol::Reply& r) {
  apps::Json j;
  j.begin_object().key("type").string(protocol::to_string(r.type)).key("seq").integer(r.seq);
  j.key("command").string(protocol::to_string(r.command)).key("command_seq").integer(r.command_seq);
  if (r.type == protocol::MsgType::nack) j.key("reason").string(protocol::to_string(r.reason));
  emit(j.end_object());
}

void emit_telemetry(const protocol::Telemetry& t) {
  apps::Json j;
  j.begin_object().key("type").string("telemetry").key("seq").integer(t.seq).key("time_ms").integer(t.time_ms);
  j.key("mode").string(mode_name(t.mode)).key("controller").string(controller_name(t.controller));
  j.key("scenario").string(scenario_name(t.scenario));
  j.key("faults").begin_array();
  for (std::uint32_t bit = 0; bit < 32; ++bit) {
    if ((t.faults & (1U << bit)) == 0U) continue;
    char name[32];
    if (runtime::fault_name(bit, name, sizeof name)) {
      j.string(name);
    } else {
      j.string(("bit_" + std::to_string(bit)).c_str());
    }
  }
  j.end_array();
  floats<12>(j.key("estimate"), t.estimate);
  floats<12>(j.key("reference"), t.reference);
  floats<6>(j.key("legs_m"), t.legs_m);
  j.key("duty").begin_array();
  for (std::int16_t d : t.duty_q15) j.number(d / 32768.0);
  j.end_array();
  floats<6>(j.key("force_n"), t.force_n);
  j.key("counters").begin_object();
  for (const runtime::CounterInfo& c : runtime::kCounterTable) j.key(c.name).integer(t.counters[c.id]);
  j.end_object();
  j.key("timing_ns").begin_object().key("fast_last").integer(t.fast_last_ns).key("fast_max").integer(t.fast_max_ns);
  j.key("slow_last").integer(t.slow_last_ns).key("slow_max").integer(t.slow_max_ns).end_object();
  j.key("link").begin_object().key("key").boolean((t.link_flags & protocol::kLinkFlagKey) != 0);
  j.key("insecure").boolean((t.link_flags & protocol::kLinkFlagInsecure) != 0);
  j.key("stopping").boolean((t.link_flags & protocol::kLinkFlagStopping) != 0);
  j.key("link_loss_ms").integer(t.link_loss_ms).key("heartbeat_age_ms").integer(t.heartbeat_age_ms).end_object();
  j.key("params").begin_object().key("load").string(runtime::to_string(static_cast<runtime::ImageLoad>(t.param_load)));
  j.key("unsaved").boolean(t.params_unsaved != 0).key("seq").integer(t.param_seq).end_object();
  j.key("calibration").begin_object();
  j.key("phase").string(runtime::to_string(static_cast<runtime::CalPhase>(t.cal_phase)));
  j.key("reason").string(runtime::to_string(static_cast<runtime::CalReason>(t.cal_reason)));
  j.key("stopped").begin_array();
  for (int i = 0; i < 6; ++i) j.boolean(((t.cal_stopped >> i) & 1U) != 0U);
  j.end_array().key("legs").begin_array();
  for (int i = 0; i < 6; ++i) {
    j.begin_object().key("result").string(runtime::to_string(static_cast<runtime::CalLegResult>(t.cal_result[i])));
    j.key("retracted_code").integer(t.cal_retracted[i]).key("extended_code").integer(t.cal_extended[i]).end_object();
  }
  j.end_array().end_object();
  emit(j.end_object());
}

int cmd_link_decode(const std::vector<std::string>& a) {
  if (a.size() != 1) return fail("link-decode: expected FILE");
  std::vector<std::uint8_t> bytes;
  if (!read_file(a[0], bytes)) return fail("link-decode: cannot read '" + a[0] + "'");
  protocol::LinkDecoder d;
  long long undecodable = 0;
  d.feed(bytes.data(), bytes.size(), [&](const std::uint8_t* p, std::size_t n) {
    protocol::Command c{};
    protocol::Reply r{};
    protocol::Telemetry t{};
    if (n >= protocol::kSignatureSize &&
        protocol::decode_command(p, n - protocol::kSignatureSize, c) == protocol::LinkDecode::ok) {
      return emit_command(c, p + n - protocol::kSignatureSize);
    }
    const protocol::LinkDecode dc = protocol::decode_command(p, n, c);
    if (dc == protocol::LinkDecode::ok) return emit_command(c, nullptr);
    protocol::ParamValue v{};
    if (protocol::decode_param_value(p, n, v) == protocol::LinkDecode::ok) return emit_param_value(v);
    protocol::ParamPage g{};
    if (protocol::decode_param_page(p, n, g) == protocol::LinkDecode::ok) return emit_param_page(g);
    const protocol::LinkDecode dr = protocol::decode_reply(p, n, r);
    if (dr == protocol::LinkDecode::ok) return emit_reply(r);
    const protocol::LinkDecode dt = protocol::decode_telemetry(p, n, t);
    if (dt == protocol::LinkDecode::ok) return emit_telemetry(t);
    // The decoder of the message's own kind says why.
    protocol::LinkDecode why = dc;
    if (dr != protocol::LinkDecode::unknown_type) why = dr;
    if (dt != protocol::LinkDecode::unknown_type) why = dt;
    ++undecodable;
    apps::Json j;
    j.begin_object().key("type").string("undecodable").key("reason").string(protocol::to_string(why));
    j.key("first_byte").integer(n > 0 ? p[0] : -1).key("bytes").integer(static_cast<long long>(n));
    emit(j.end_object());
  });
  const protocol::LinkCounters& k = d.counters();
  apps::Json summary;
  summary.begin_object()
      .key("frames").integer(k.frames)
      .key("crc_errors").integer(k.crc_errors)
      .key("malformed").integer(k.malformed)
      .key("oversized").integer(k.oversized)
      .key("undecodable").integer(undecodable)
      .end_object();
  emit(summary);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // CLI11 reads the line (options anywhere, --help on every command); each command then gets
  // its arguments in one canonical order, numbers still as text so that their errors name
  // the offending argument.
  CLI::App app{"stewart_model: the platform model from the command line (JSON on stdout; m, rad, s)"};
  app.require_subcommand(1);
  std::string profile_name = "default";
  app.add_option("--profile", profile_name, "paper or default")->capture_default_str();
  std::vector<std::string> pose, lengths, guess, state;
  std::string design, file, format = "hfi-a9", smoothing;
  auto* ik = app.add_subcommand("ik", "leg lengths and the Jacobian at a pose");
  ik->add_option("pose", pose, "X Y Z ROLL PITCH YAW")->required();
  auto* fk = app.add_subcommand("fk", "the pose from six leg lengths (exit 1 if it does not converge)");
  fk->add_option("lengths", lengths, "S1 .. S6")->required();
  fk->add_option("--guess", guess, "X Y Z ROLL PITCH YAW to start from")->expected(6);
  auto* lqr = app.add_subcommand("lqr", "the LQR gain of the profile");
  lqr->add_option("--design", design, "continuous or discrete (default: the profile's)");
  auto* dynamics = app.add_subcommand("dynamics", "M, C nu, G and H at a pose and twist (omega in {B})");
  dynamics->add_option("state", state, "X Y Z ROLL PITCH YAW VX VY VZ WX WY WZ")->required();
  auto* trajectory = app.add_subcommand("trajectory", "check a trajectory file and report its rates");
  trajectory->add_option("file", file, "FILE.csv")->required();
  trajectory->add_option("--smoothing", smoothing, "the spline's smoothing (0 interpolates)");
  auto* imu = app.add_subcommand("imu-decode", "a captured IMU byte file as JSON lines");
  imu->add_option("file", file, "FILE")->required();
  imu->add_option("--format", format, "hfi-a9 or witmotion")->capture_default_str();
  auto* link = app.add_subcommand("link-decode", "a captured link byte stream as JSON lines");
  link->add_option("file", file, "FILE")->required();
  const int rc = apps::parse_command_line(app, argc, argv, "stewart_model");
  if (rc >= 0) return rc;
  const params::Profile* profile = params::find_profile(profile_name.c_str());
  if (profile == nullptr) return fail("unknown profile '" + profile_name + "' (paper or default)");
  std::vector<std::string> rest;
  if (*ik) return cmd_ik(*profile, pose);
  if (*fk) {
    rest = lengths;
    if (!guess.empty()) {
      rest.push_back("--guess");
      rest.insert(rest.end(), guess.begin(), guess.end());
    }
    return cmd_fk(*profile, rest);
  }
  if (*lqr) {
    if (!design.empty()) rest = {"--design", design};
    return cmd_lqr(*profile, rest);
  }
  if (*dynamics) return cmd_dynamics(*profile, state);
  if (*trajectory) {
    rest = {file};
    if (!smoothing.empty()) rest.insert(rest.end(), {"--smoothing", smoothing});
    return cmd_trajectory(rest);
  }
  if (*imu) return cmd_imu_decode({file, "--format", format});
  return cmd_link_decode({file});
}
