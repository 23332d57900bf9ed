// stewart_model: the platform model from the command line, for people calibrating and
// checking a platform and for scripts. JSON on stdout; errors on stderr, non-zero exit.
//
//   stewart_model [--profile paper|default] COMMAND ARGS...
//   ik X Y Z ROLL PITCH YAW                 -> {"legs_m":[6],"jacobian":[[6]x6]}
//   fk S1..S6 [--guess X Y Z ROLL PITCH YAW] -> {"pose":[6],"converged":b,"iterations":n,
//                                               "residual_m":r,"status":s}   (exit 1 if not converged)
//   lqr [--design continuous|discrete]      -> {"K":[[12]x6],"design":..,"iterations":n,"residual":r}
//   loop [--set NAME=VALUE]...             -> {"dt_s":..,"fast":{..},"duty_per_m_s":..,
//                                              "controllers":{"NAME":{"kind":..,"kp":[6],..}|null}}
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
//   check X Y Z ROLL PITCH YAW [--from X Y Z ROLL PITCH YAW --time S]
//                                           -> the firmware's check of a pose (or of a goto from
//                                              --from, its whole path): {"ok","reason","limit",
//                                              "leg","value","bound","over","text",..,"legs_m",
//                                              "joints"}   (exit 1 if refused)
//   reach X Y Z ROLL PITCH YAW --along [-]AXIS [--max D] [--step S]
//                                           -> {"distance","limited","stop":{finding}}: how far
//                                              the pose can move along the axis
//   slice [--centre X Y Z ROLL PITCH YAW] [--axes A,B] [--half HA HB] [--n N]
//                                           -> a grid of the plane through the centre: each cell
//                                              the limit that refuses it (0 inside)
// Units: m, rad, s; the twist of `dynamics` has omega in {B}.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "cli/cli_conventions.hpp"
#include "cli/param_assignment.hpp"
#include "cli/parse_number.hpp"
#include "control/controller_bank.hpp"
#include "control/lqr.hpp"
#include "fastloop/config.hpp"
#include "link/stream_feeder.hpp"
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
#include "trajectory/trajectory.hpp"
#include "workspace/workspace_view.hpp"
#include "link/telemetry_view.hpp"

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

using Json = nlohmann::ordered_json;

void emit(const Json& j) { std::printf("%s\n", j.dump().c_str()); }

// A vector as an array, a matrix as an array of rows; non-finite values become null.
template <class Derived>
Json vector_json(const Eigen::MatrixBase<Derived>& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(static_cast<double>(v(i)));
  return a;
}
template <class Derived>
Json matrix_json(const Eigen::MatrixBase<Derived>& m) {
  Json a = Json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) a.push_back(vector_json(m.row(r)));
  return a;
}

int cmd_ik(const params::Profile& p, const std::vector<std::string>& a) {
  double v[6];
  std::string err;
  if (!numbers(a, 0, 6, v, err) || a.size() != 6) return fail("ik: " + (err.empty() ? "expected 6 numbers" : err));
  model::Legs legs;
  model::inverse_kinematics(model::make_geometry(p.geometry), vec6(v), legs);
  Json j;
  j["legs_m"] = vector_json(legs.length_m);
  j["jacobian"] = matrix_json(legs.jacobian);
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
  Json j;
  j["pose"] = vector_json(r.pose);
  j["converged"] = r.converged();
  j["iterations"] = r.iterations;
  j["residual_m"] = r.residual_m;
  j["status"] = model::to_string(r.status);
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
  Json j;
  j["K"] = matrix_json(d.K);
  j["design"] = d.discrete ? "discrete" : "continuous";
  j["iterations"] = d.iterations;
  j["residual"] = d.residual;
  emit(j);
  return 0;
}

// The closed loop's linear model in numbers, for tools/frf_model.py: the fast loop's as the
// firmware runs them (its fixed-point coefficients), the leg's speed per unit of duty (the
// datasheet's line at the bridge's voltage), the duty the feed-forward asks per m/s, and
// every controller's law near the reference (null for one that offers none), all for the
// parameters as they would be after the sets.
int cmd_loop(const params::Profile& p, const std::vector<std::string>& sets) {
  runtime::ParamStore store(p);
  Json applied = Json::object();
  for (const std::string& s : sets) {
    apps::ParamAssignment a;
    std::string err;
    if (!apps::assign_param(store, s, a, err)) return fail("loop: " + err);
    applied[a.name] = a.value;
  }
  const params::RuntimeParams& v = store.values();
  const fastloop::FastConfig c = fastloop::make_fast_config(v.fast);
  const params::Actuator& act = p.actuator;
  Json j;
  j["profile"] = p.name;
  j["params"] = applied;
  j["dt_s"] = p.dt_s;
  j["fast"] = {{"tick_hz", v.fast.tick_hz},
               {"ticks_per_slow_step", v.fast.ticks_per_slow_step},
               {"position_alpha", c.position_alpha.to_double()},
               {"kp", c.kp.to_double()},
               {"ki_per_tick", c.ki.to_double()},
               {"kv", c.kv.to_double()},
               {"speed_per_duty_m_s", act.max_speed_m_s * (act.supply_v - act.bridge_drop_v) / act.supply_v}};
  j["duty_per_m_s"] = act.back_emf_v_s_m / (act.supply_v - act.bridge_drop_v);
  // A streamed reference's points are this far apart; the firmware interpolates their
  // accelerations linearly between them (control/reference.cpp).
  j["stream_spacing_s"] = station::StreamFeeder::kStreamSpacing_s;
  const control::ControllerBank bank(p);
  Json laws = Json::object();
  for (const control::ControllerInfo& info : control::kControllerTable) {
    control::LinearLaw law;
    if (!bank.linearised(info.id, v.controllers, law)) {
      laws[info.name] = nullptr;
      continue;
    }
    Json l;
    l["kind"] = law.kind == control::LinearLaw::Kind::ahead ? "ahead" : "commanded";
    l["feedforward"] = law.feedforward;
    l["kp"] = std::vector<double>(law.kp.data(), law.kp.data() + 6);
    l["kd"] = std::vector<double>(law.kd.data(), law.kd.data() + 6);
    l["ki"] = std::vector<double>(law.ki.data(), law.ki.data() + 6);
    laws[info.name] = l;
  }
  j["controllers"] = laws;
  emit(j);
  return 0;
}

int cmd_dynamics(const params::Profile& p, const std::vector<std::string>& a) {
  double v[12];
  std::string err;
  if (!numbers(a, 0, 12, v, err) || a.size() != 12)
    return fail("dynamics: " + (err.empty() ? "expected 12 numbers" : err));
  const model::DynamicsModel m = model::make_dynamics_model(p);
  model::Legs legs;
  model::inverse_kinematics(m.geometry, vec6(v), legs);
  model::Dynamics d;
  model::compute_dynamics(m, vec6(v + 6), legs, d);
  Json j;
  j["M"] = matrix_json(d.M);
  j["C_nu"] = vector_json(d.C_nu);
  j["G"] = vector_json(d.G);
  j["H"] = matrix_json(d.H);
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
  Json j;
  j["rows"] = t.rows();
  j["start_s"] = t.start_s();
  j["end_s"] = t.end_s();
  j["max_rate"] = vector_json(max_rate);
  j["max_accel"] = vector_json(max_accel);
  emit(j);
  return 0;
}

// A pose's check, as the firmware checks a goto's target, or with --from and --time the whole
// goto from there.
int cmd_check(const params::Profile& p, const std::vector<std::string>& pose, const std::vector<std::string>& from,
              const std::string& time) {
  double v[6];
  std::string err;
  if (!numbers(pose, 0, 6, v, err) || pose.size() != 6)
    return fail("check: " + (err.empty() ? "expected 6 numbers" : err));
  const runtime::CommandLimits limits = runtime::make_command_limits(p);
  const model::Vec6 q = vec6(v);
  runtime::PoseFinding f;
  const bool path = !from.empty() || !time.empty();
  if (path) {
    double w[6], t = 0;
    if (from.size() != 6 || !numbers(from, 0, 6, w, err))
      return fail("check: --from wants 6 numbers" + (err.empty() ? "" : ": " + err));
    if (time.empty() || !apps::parse_number(time, t)) return fail("check: --from wants --time S, a finite number");
    f = runtime::explain_goto(limits, vec6(w), q, t);
  } else {
    f = runtime::explain_pose(limits, q);
  }
  Json j = station::finding_json(f, path);
  model::Legs legs;
  model::inverse_kinematics(limits.geometry, q, legs);
  j["legs_m"] = vector_json(legs.length_m);
  j["joints"] = station::joint_angles_json(limits, q);
  emit(j);
  return f.ok() ? 0 : 1;
}

int cmd_reach(const params::Profile& p, const std::vector<std::string>& pose, const std::string& along,
              const std::string& max_text, const std::string& step_text) {
  double v[6];
  std::string err;
  if (!numbers(pose, 0, 6, v, err) || pose.size() != 6)
    return fail("reach: " + (err.empty() ? "expected 6 numbers" : err));
  double max = station::kDefaultSearch, step = station::kDefaultSearch;
  if (!max_text.empty() && (!apps::parse_number(max_text, max) || max <= 0))
    return fail("reach: --max is a positive number");
  if (!step_text.empty() && (!apps::parse_number(step_text, step) || step <= 0))
    return fail("reach: --step is a positive number");
  Json j;
  if (!station::axis_reach_json(runtime::make_command_limits(p), vec6(v), along, max, step, j, err)) {
    return fail("reach: " + err);
  }
  emit(j);
  return 0;
}

int cmd_slice(const params::Profile& p, const std::vector<std::string>& centre, const std::string& axes,
              const std::vector<std::string>& half, const std::string& n_text) {
  station::SliceSpec s;
  s.centre = model::home_pose(p.geometry);
  std::string err;
  if (!centre.empty()) {
    double v[6];
    if (centre.size() != 6 || !numbers(centre, 0, 6, v, err))
      return fail("slice: --centre wants 6 numbers" + (err.empty() ? "" : ": " + err));
    s.centre = vec6(v);
  }
  const std::size_t comma = axes.find(',');
  if (comma == std::string::npos) return fail("slice: --axes is A,B: two of x y z roll pitch yaw");
  s.axis_a = station::pose_axis(axes.substr(0, comma));
  s.axis_b = station::pose_axis(axes.substr(comma + 1));
  s.half_a = s.axis_a >= 3 ? 1.0 : 0.3;
  s.half_b = s.axis_b >= 3 ? 1.0 : 0.3;
  if (!half.empty()) {
    double h[2];
    if (half.size() != 2 || !numbers(half, 0, 2, h, err))
      return fail("slice: --half wants 2 numbers" + (err.empty() ? "" : ": " + err));
    s.half_a = h[0];
    s.half_b = h[1];
  }
  if (!n_text.empty()) {
    double n = 0;
    if (!apps::parse_number(n_text, n) || n != std::floor(n)) return fail("slice: --n is a whole number");
    s.n = static_cast<int>(std::fmin(std::fmax(n, -1.0), 1e6));
  }
  Json j = station::workspace_slice_json(runtime::make_command_limits(p), s);
  if (j.contains("error")) return fail("slice: " + j["error"].get<std::string>());
  j["profile"] = p.name;
  j["base_radius_m"] = p.geometry.base_radius_m;
  j["platform_radius_m"] = p.geometry.platform_radius_m;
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
Json floats(const float* v) {
  Json a = Json::array();
  for (int i = 0; i < N; ++i) a.push_back(static_cast<double>(v[i]));
  return a;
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
  Json summary;
  if (format == "hfi-a9") {
    protocol::HfiA9Decoder d;
    d.feed(bytes.data(), bytes.size(), [](const protocol::HfiFrame& f) {
      Json j;
      if (f.type == protocol::HfiFrame::Type::gyro_accel_mag) {
        j["type"] = "gyro_accel_mag";
        j["stamp"] = f.stamp;
        j["gyro_rad_s"] = floats<3>(f.value);
        j["accel_g"] = floats<3>(f.value + 3);
        j["mag"] = floats<3>(f.value + 6);
      } else {
        j["type"] = "euler";
        j["stamp"] = f.stamp;
        j["euler_deg"] = floats<3>(f.value);
      }
      emit(j);
    });
    summary["frames"] = d.counters().frames;
    summary["crc_errors"] = d.counters().crc_errors;
    summary["bytes_skipped"] = d.counters().bytes_skipped;
  } else {
    protocol::WitMotionDecoder d;
    d.feed(bytes.data(), bytes.size(), [](const protocol::WitPacket& p) {
      Json j;
      switch (p.type) {
        case protocol::WitPacket::Type::accel:
          j["type"] = "accel";
          j["g"] = floats<3>(p.value);
          j["temp_c"] = p.temp_c;
          break;
        case protocol::WitPacket::Type::gyro:
          j["type"] = "gyro";
          j["deg_s"] = floats<3>(p.value);
          j["temp_c"] = p.temp_c;
          break;
        case protocol::WitPacket::Type::angle:
          j["type"] = "angle";
          j["deg"] = floats<3>(p.value);
          break;
      }
      emit(j);
    });
    summary["frames"] = d.counters().packets;
    summary["crc_errors"] = d.counters().checksum_errors;
    summary["bytes_skipped"] = d.counters().bytes_skipped;
    summary["unknown_types"] = d.counters().unknown_types;
  }
  emit(summary);
  return 0;
}

// A signed command: its decoded fields (station/telemetry_view.hpp), and the trailer's key,
// sender and stamp (the tag is not checked here: there is no key, only shown to be there).
void emit_command(const protocol::Command& c, const std::uint8_t* trailer) {
  Json j = station::command_json(c);
  if (trailer != nullptr) {
    long long stamp = 0;
    for (int i = 5; i >= 0; --i) stamp = (stamp << 8) | trailer[2 + i];
    Json fields;
    fields["type"] = j["type"];
    fields["seq"] = j["seq"];
    fields["signed"] = {{"key_id", trailer[0]}, {"sender", trailer[1]}, {"stamp", stamp}};
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (it.key() != "type" && it.key() != "seq") fields[it.key()] = it.value();
    }
    j = fields;
  }
  emit(j);
}

void emit_param_value(const protocol::ParamValue& v) {
  const params::ParamInfo* row = params::find_param(v.id);
  Json j;
  j["type"] = "param_value";
  j["seq"] = v.seq;
  j["command_seq"] = v.command_seq;
  j["id"] = v.id;
  j["name"] = row != nullptr ? row->name : "unknown";
  j["value"] = v.value;
  j["modified"] = v.modified != 0;
  emit(j);
}

void emit_param_page(const protocol::ParamPage& g) {
  Json j;
  j["type"] = "param_page";
  j["seq"] = g.seq;
  j["command_seq"] = g.command_seq;
  j["total"] = g.total;
  j["first"] = g.first;
  j["entries"] = Json::array();
  for (int k = 0; k < g.count && k < protocol::kParamPageEntries; ++k) {
    const protocol::ParamEntry& e = g.entry[k];
    Json x;
    x["id"] = e.id;
    x["name"] = std::string(e.name, strnlen(e.name, sizeof e.name));
    x["unit"] = std::string(e.unit, strnlen(e.unit, sizeof e.unit));
    x["value"] = e.value;
    x["default"] = e.default_value;
    x["min"] = e.min;
    x["max"] = e.max;
    x["modified"] = e.modified != 0;
    j["entries"].push_back(x);
  }
  emit(j);
}

void emit_telemetry(const protocol::Telemetry& t) {
  Json j;
  j["type"] = "telemetry";
  const Json fields = station::telemetry_json(t);  // kept: items() of a temporary would dangle
  for (const auto& [k, v] : fields.items()) j[k] = v;
  emit(j);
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
    protocol::Timing timing{};
    const protocol::LinkDecode dg = protocol::decode_timing(p, n, timing);
    if (dg == protocol::LinkDecode::ok) {
      Json j;
      j["type"] = "timing";
      j["seq"] = timing.seq;
      const Json fields = station::timing_json(timing);
      for (const auto& [key, value] : fields.items()) j[key] = value;
      return emit(j);
    }
    protocol::Frames frames{};
    const protocol::LinkDecode df = protocol::decode_frames(p, n, frames);
    if (df == protocol::LinkDecode::ok) {
      Json j;
      j["type"] = "frames";
      j["seq"] = frames.seq;
      j["time_ms"] = frames.time_ms;
      const std::vector<float> values(std::begin(frames.frames), std::end(frames.frames));
      j["work"] = std::vector<float>(values.begin(), values.begin() + 6);
      j["tool"] = std::vector<float>(values.begin() + 6, values.begin() + 12);
      j["pivot"] = std::vector<float>(values.begin() + 12, values.end());
      return emit(j);
    }
    const protocol::LinkDecode dr = protocol::decode_reply(p, n, r);
    if (dr == protocol::LinkDecode::ok) return emit(station::reply_json(r));
    const protocol::LinkDecode dt = protocol::decode_telemetry(p, n, t);
    if (dt == protocol::LinkDecode::ok) return emit_telemetry(t);
    // The decoder of the message's own kind says why.
    protocol::LinkDecode why = dc;
    if (dr != protocol::LinkDecode::unknown_type) why = dr;
    if (dt != protocol::LinkDecode::unknown_type) why = dt;
    if (dg != protocol::LinkDecode::unknown_type) why = dg;
    if (df != protocol::LinkDecode::unknown_type) why = df;
    ++undecodable;
    Json j;
    j["type"] = "undecodable";
    j["reason"] = protocol::to_string(why);
    j["first_byte"] = n > 0 ? p[0] : -1;
    j["bytes"] = n;
    emit(j);
  });
  const protocol::LinkCounters& k = d.counters();
  Json summary;
  summary["frames"] = k.frames;
  summary["crc_errors"] = k.crc_errors;
  summary["malformed"] = k.malformed;
  summary["oversized"] = k.oversized;
  summary["undecodable"] = undecodable;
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
  std::vector<std::string> sets;
  auto* loop =
      app.add_subcommand("loop", "the closed loop's linear model: the fast loop's and each controller's numbers");
  loop->add_option("--set", sets, "NAME=VALUE: a parameter as set in IDLE (docs/parameters.md); repeatable");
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
  std::vector<std::string> from, centre, half;
  std::string time, along, max_text, step_text, axes = "x,y", n_text;
  auto* check = app.add_subcommand("check", "the firmware's check of a pose, or of a goto's path (exit 1 if refused)");
  check->add_option("pose", pose, "X Y Z ROLL PITCH YAW")->required();
  check->add_option("--from", from, "X Y Z ROLL PITCH YAW: check a goto from here")->expected(6);
  check->add_option("--time", time, "the goto's duration, s");
  auto* reach = app.add_subcommand("reach", "how far a pose can move along an axis");
  reach->add_option("pose", pose, "X Y Z ROLL PITCH YAW")->required();
  reach->add_option("--along", along, "[-]x, y, z, roll, pitch or yaw")->required();
  reach->add_option("--max", max_text, "search no further (m or rad; 0.5 m, pi rad)");
  reach->add_option("--step", step_text, "the search's step (1 mm, 0.01 rad)");
  auto* slice = app.add_subcommand("slice", "a plane of the workspace as a grid of limits");
  slice->add_option("--centre", centre, "X Y Z ROLL PITCH YAW (default home)")->expected(6);
  slice->add_option("--axes", axes, "the plane's two axes, A,B")->capture_default_str();
  slice->add_option("--half", half, "the half-widths HA HB (0.3 m, 1 rad)")->expected(2);
  slice->add_option("--n", n_text, "cells per side, 2..401 (121)");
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
  if (*loop) return cmd_loop(*profile, sets);
  if (*trajectory) {
    rest = {file};
    if (!smoothing.empty()) rest.insert(rest.end(), {"--smoothing", smoothing});
    return cmd_trajectory(rest);
  }
  if (*imu) return cmd_imu_decode({file, "--format", format});
  if (*check) return cmd_check(*profile, pose, from, time);
  if (*reach) return cmd_reach(*profile, pose, along, max_text, step_text);
  if (*slice) return cmd_slice(*profile, centre, axes, half, n_text);
  return cmd_link_decode({file});
}
