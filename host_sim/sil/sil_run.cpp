#include "sil/sil_run.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>

#include <nlohmann/json.hpp>

#include "devices/sensors.hpp"
#include "link/telemetry_view.hpp"
#include "model/frames.hpp"
#include "model/geometry.hpp"
#include "model/kinematics.hpp"
#include "pil/qemu_target.hpp"
#include "params/param_table.hpp"
#include "protocol/link_messages.hpp"
#include "record/link_recorder.hpp"
#include "runtime/calibration_routine.hpp"
#include "runtime/faults.hpp"
#include "runtime/firmware.hpp"
#include "sil/local_target.hpp"
#include "sil/operator_script.hpp"
#include "sil/run_csv.hpp"
#include "sil/run_metrics.hpp"
#include "sil/sim_devices.hpp"
#include "trajectory/trajectory.hpp"

namespace stewart::sim {
namespace {

// The user's frames the run's --set parameters give the firmware (model/frames.hpp): the
// scenario's poses are in them, and the metrics judge the true pose against the scenario's
// reference as the platform's.
model::UserFrames frames_of(const SilConfig& c) {
  params::RuntimeParams v = params::default_runtime_params(*c.profile);
  for (const SilConfig::ParamSet& set : c.param_sets) {
    if (const params::ParamInfo* row = params::find_param(set.id)) row->set(v, set.value);
  }
  return model::UserFrames(v.frames);
}

using model::Vec12;
using model::Vec6;

constexpr double kTick_s = 1e-3;
constexpr double kBootLimit_s = 5.0;
constexpr double kHoldDuration_s = 10.0;
constexpr double kProgressAbove_s = 5.0;  // shorter runs need no progress bar

// A progress bar on stderr, redrawn when the percentage changes.
class ProgressBar {
 public:
  explicit ProgressBar(bool on) : on_(on) {}
  ~ProgressBar() {
    if (on_) std::fprintf(stderr, "\n");
  }
  void show(double ts, double duration_s) {
    if (!on_) return;
    const int pct = static_cast<int>(100.0 * ts / duration_s);
    if (pct == last_) return;
    last_ = pct;
    std::fprintf(stderr, "\r[%-50s] %3d%% %5.1f / %.0f s", std::string(static_cast<std::size_t>(pct / 2), '#').c_str(),
                 pct, ts, duration_s);
  }

 private:
  bool on_;
  int last_ = -1;
};

}  // namespace

SilResult run_sil(const SilConfig& c) {
  SilResult r;
  const auto wall0 = std::chrono::steady_clock::now();
  const params::Profile& p = *c.profile;
  scenarios::Trajectory traj;
  const bool streaming = !c.trajectory_file.empty() || !c.trajectory_text.empty();
  if (streaming) {
    scenarios::TrajectoryError err;
    const bool text = !c.trajectory_text.empty();
    if (!(text ? traj.parse(c.trajectory_text, 0.0, err) : traj.load(c.trajectory_file, 0.0, err))) {
      const std::string& what = text ? c.trajectory_name : c.trajectory_file;
      r.error = what + (err.line > 0 ? ":" + std::to_string(err.line) : std::string()) + ": " + err.message;
      return r;
    }
  }
  std::mt19937_64 seeds(c.seed);
  OdePlant plant(p, c.plant, c.payload, c.has_start_pose ? c.start_pose : model::home_pose(p.geometry));
  Potentiometers pots(p, c.sensors, seeds());
  ImuSim imu(c.sensors, p.mass.gravity_m_s2, seeds());
  std::mt19937_64 garbage_rng(seeds());
  SimDevices dev(plant, pots, imu);
  std::unique_ptr<Target> target;
  if (c.pil_image.empty()) {
    target = std::make_unique<LocalTarget>(p, dev, c.rtl_fast_loop);
  } else {
    auto q = std::make_unique<QemuTarget>(c.pil_image, dev, dev.telemetry);
    if (!q->started()) {
      r.error = q->error();
      return r;
    }
    target = std::move(q);
  }
  Target* fw = target.get();

  control::ReferenceGenerator gen;
  gen.start(c.scenario, model::home_pose(p.geometry));
  const model::UserFrames frames = frames_of(c);
  double duration = c.duration_s > 0.0 ? c.duration_s : (streaming ? traj.end_s() - traj.start_s() : gen.duration_s());
  if (!std::isfinite(duration)) duration = kHoldDuration_s;

  RunCsv csv;
  if (!c.out_dir.empty() && !csv.open(c.out_dir + "/run.csv")) {
    r.error = "cannot write " + c.out_dir + "/run.csv";
    return r;
  }
  // The link, recorded as stewartctl records it (record/link_recorder.hpp).
  record::LinkRecorder recording(p);
  if (!c.out_dir.empty()) {
    if (!recording.open(c.out_dir + "/run.mcap", "stewart_sim")) {
      r.error = "cannot write " + c.out_dir + "/run.mcap: " + recording.error();
      return r;
    }
    dev.tap = &recording;
  }

  // Boot to IDLE, then configure and start as a user would, over the link.
  OperatorScript console(c, streaming ? &traj : nullptr);
  std::uint64_t k = 0;
  bool started = false;
  std::uint64_t start_tick = 0;
  const std::uint64_t boot_ticks = static_cast<std::uint64_t>(kBootLimit_s / kTick_s);
  ErrorMetrics errors(duration);
  HoldMeter hold;
  EffortMeter effort;
  const model::JointGeometry joints = model::make_geometry(p.geometry);
  FaultTiming fault_timing(c.faults, joints);
  const std::uint64_t cal_ticks =
      c.calibrate ? static_cast<std::uint64_t>(OperatorScript::calibration_limit_s() / kTick_s) : 0U;
  const std::uint64_t total_limit =
      boot_ticks + cal_ticks + static_cast<std::uint64_t>(std::llround(duration / kTick_s));
  {
    ProgressBar progress(c.progress && duration >= kProgressAbove_s);
    for (; k < total_limit; ++k) {
      const double t = static_cast<double>(k) * kTick_s;
      const double ts = started ? static_cast<double>(k - start_tick) * kTick_s : -1.0;
      if (started && ts >= duration) break;
      dev.t_s = t;

      // Injected faults (scenario time).
      const bool background = !started || apply_faults(c.faults, ts, k, imu, pots, dev, garbage_rng);

      const PlantState truth = plant.state();
      imu.advance(t, truth);
      if (!fw->run_tick(background)) {
        r.error = fw->error();
        break;
      }
      plant.step(kTick_s);
      if (r.faults_seen == 0U) r.first_faults = fw->faults();
      r.faults_seen |= fw->faults();

      if (!started) {
        const OperatorScript::Next next = console.before_start(k, t, fw->mode(), truth, gen, dev, r);
        if (next == OperatorScript::Next::kStop) break;
        if (next == OperatorScript::Next::kStart) {
          // The firmware holds the pose it is at when the scenario starts (its estimate), not
          // home: after a calibration, which ends at home, the two differ by what the homing
          // left (a fraction of a millimetre). The metrics' hold reference is the true pose then.
          if (!streaming && c.scenario == control::Scenario::hold) gen.start(c.scenario, frames.to_user(truth.q));
          started = true;
          start_tick = k + 1;  // the commands are handled in the next millisecond
        }
        continue;
      }
      console.during(k - start_tick, ts, duration, fw->mode(), dev);

      // The scenario's own reference (not the firmware's, which becomes a hold when it
      // faults), sampled on the same time base, as the platform's.
      const control::Reference ref =
          control::to_platform(frames, streaming ? traj.sample(traj.start_s() + ts) : gen.sample(ts));
      fault_timing.add(ts, truth, *fw, ref);
      hold.add(ref, truth, dev.duty(), ts);
      effort.add(dev.duty());

      // The errors at every slow step.
      if ((k + 1) % static_cast<std::uint64_t>(params::kFastLoop.ticks_per_slow_step) != 0) continue;
      RunCsv::Row row;
      row.truth << truth.q, truth.qdot;
      row.estimate = fw->estimate();
      const ErrorMetrics::Sample e = errors.add(ts, row.truth, row.estimate, ref);
      if (csv.is_open()) {
        row.t_s = ts;
        row.ref_q = ref.q;
        row.ref_qdot = ref.qdot;
        row.legs_true_m = truth.legs_m;
        row.legs_measured_m = fw->legs_measured_m();
        row.duty = dev.duty();
        row.force_n = fw->force_n();
        row.mode = runtime::to_string(fw->mode());
        row.faults = fw->faults();
        row.e_t = e.e_t;
        row.e_l = e.e_l;
        csv.write(row);
      }
      progress.show(ts, duration);
    }
  }
  csv.close();
  dev.tap = nullptr;
  if (recording.is_open() && !recording.close() && r.error.empty()) r.error = "run.mcap: " + recording.error();

  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  r.sim_s = started ? static_cast<double>(k - start_tick) * kTick_s : 0.0;
  r.rtf = r.wall_s > 0.0 ? (r.boot_s + r.sim_s) / r.wall_s : 0.0;
  errors.finish(r);
  hold.finish(r);
  effort.finish(r);
  fault_timing.finish(r);
  r.deadline_overruns = fw->slow_overruns();
  r.fw_heap_allocs = fw->heap_allocs();
  r.fast_tick_insns_max = fw->fast_tick_insns_max();
  r.slow_step_insns_max = fw->slow_step_insns_max();
  r.faults = fw->faults();
  r.final_mode = runtime::to_string(fw->mode());
  if (model::Vec3 bias; fw->rate_bias(bias)) {
    r.rate_bias_error_rad_s = (bias - imu.rate_bias_rad_s()).cwiseAbs().maxCoeff();
  }
  if (r.calibration.run) {
    CalibrationReport& cr = r.calibration;
    const protocol::Telemetry& tel = dev.telemetry;
    cr.phase = runtime::to_string(static_cast<runtime::CalPhase>(tel.cal_phase));
    cr.reason = runtime::to_string(static_cast<runtime::CalReason>(tel.cal_reason));
    for (int i = 0; i < 6; ++i) {
      cr.leg_result[i] = runtime::to_string(static_cast<runtime::CalLegResult>(tel.cal_result[i]));
      cr.retracted[i] = tel.cal_retracted[i];
      cr.extended[i] = tel.cal_extended[i];
      cr.true_retracted[i] = pots.true_retracted_code(i);
      cr.true_extended[i] = pots.true_extended_code(i);
      cr.max_error_codes = std::fmax(cr.max_error_codes, std::fabs(cr.retracted[i] - cr.true_retracted[i]));
      cr.max_error_codes = std::fmax(cr.max_error_codes, std::fabs(cr.extended[i] - cr.true_extended[i]));
    }
  }
  if (!r.error.empty()) return r;  // the target stopped answering
  if (r.calibration.run && !console.calibration_done()) {
    r.error = "the calibration did not finish (mode " + r.final_mode + ")";
  } else if (r.calibration.run && r.calibration.phase != "passed") {
    r.error = "the calibration ended " + r.calibration.phase + " (" + r.calibration.reason + ")";
  }
  if (!r.error.empty()) return r;
  if (!started) {
    // The operator gave up on a refused command (the last nack says which), or waited for
    // IDLE in vain.
    for (auto rep = dev.replies.rbegin(); rep != dev.replies.rend(); ++rep) {
      if (rep->type != protocol::MsgType::nack) continue;
      r.error = std::string("the run never started: the firmware refused ") + protocol::to_string(rep->command) + ": " +
                protocol::to_string(rep->reason) + " (" + protocol::meaning(rep->reason) + ")";
      return r;
    }
    r.error = "the firmware did not reach IDLE within 5 s of boot (mode " + r.final_mode + ")";
    return r;
  }
  for (const protocol::Reply& rep : dev.replies) {
    // Points already on their way when the platform faulted are refused as `faulted`: the
    // fault is the run's result (judged as detected or unexpected), not a refused command.
    if (rep.type == protocol::MsgType::nack && rep.command == protocol::MsgType::stream_point &&
        rep.reason == protocol::NackReason::faulted) {
      continue;
    }
    // An arm asked for while the controller prepared its parameters, asked again until it
    // was taken (the run started, so it was).
    if (rep.type == protocol::MsgType::nack && rep.command == protocol::MsgType::arm &&
        rep.reason == protocol::NackReason::controller_not_ready) {
      continue;
    }
    if (rep.type == protocol::MsgType::nack) {
      r.error = std::string("the firmware refused ") + protocol::to_string(rep.command) + ": " +
                protocol::to_string(rep.reason);
      return r;
    }
  }
  r.ok = true;
  return r;
}

std::string summary_json(const SilConfig& c, const SilResult& r) {
  nlohmann::ordered_json j;
  j["scenario"] = !c.trajectory_text.empty()  ? c.trajectory_name
                  : c.trajectory_file.empty() ? std::string(control::to_string(c.scenario))
                                              : c.trajectory_file;
  j["controller"] = control::controller_name(c.controller);
  j["estimator"] = estimation::estimator_name(c.estimator);
  j["profile"] = c.profile->name;
  j["seed"] = c.seed;
  j["target"] = c.pil_image.empty() ? "sil" : "pil";
  j["fastloop"] = c.rtl_fast_loop ? "rtl" : "cpu";
  if (!c.ideal.empty()) j["ideal"] = c.ideal;
  for (const SilConfig::ParamSet& set : c.param_sets) j["params"][set.name] = set.value;
  if (c.sensors.pot_offset_max_codes > 0.0 || c.sensors.pot_span_error_max > 0.0) {
    j["pot_error"] = {{"offset_max_codes", c.sensors.pot_offset_max_codes},
                      {"span_error_max", c.sensors.pot_span_error_max}};
  }
  if (r.calibration.run) {
    const CalibrationReport& cr = r.calibration;
    nlohmann::ordered_json cal;
    cal["phase"] = cr.phase;
    cal["reason"] = cr.reason;
    cal["duration_s"] = cr.duration_s;
    cal["max_error_codes"] = cr.max_error_codes;
    cal["home_error_m"] = cr.home_error_m;
    cal["home_error_rad"] = cr.home_error_rad;
    cal["legs"] = nlohmann::ordered_json::array();
    for (int i = 0; i < 6; ++i) {
      nlohmann::ordered_json leg;
      leg["result"] = cr.leg_result[i];
      leg["retracted"] = cr.retracted[i];
      leg["true_retracted"] = cr.true_retracted[i];
      leg["extended"] = cr.extended[i];
      leg["true_extended"] = cr.true_extended[i];
      cal["legs"].push_back(leg);
    }
    j["calibration"] = cal;
  }
  j["ok"] = r.ok;
  if (!r.ok) j["error"] = r.error;
  j["boot_s"] = r.boot_s;
  j["sim_s"] = r.sim_s;
  j["wall_s"] = r.wall_s;
  j["rtf"] = r.rtf;
  j["e_t_final"] = r.e_t_final;
  j["e_l_final"] = r.e_l_final;
  j["e_l_final_parts"] = {{"pose", r.e_l_final_parts.pose},
                          {"linear_rate", r.e_l_final_parts.linear_rate},
                          {"angular_rate", r.e_l_final_parts.angular_rate}};
  j["e_t_rms"] = r.e_t_rms;
  j["e_l_rms"] = r.e_l_rms;
  j["duty_rms"] = r.duty_rms;
  nlohmann::ordered_json max_error;
  const char* axes[6] = {"x_m", "y_m", "z_m", "roll_rad", "pitch_rad", "yaw_rad"};
  for (int a = 0; a < 6; ++a) max_error[axes[a]] = r.max_error[a];
  j["max_error"] = max_error;
  const auto hold_json = [](const SilResult::HoldFigures& h) {
    nlohmann::ordered_json o;
    o["duration_s"] = h.duration_s;
    o["duty_sign_changes_per_s"] = nlohmann::ordered_json::array();
    double worst = 0.0;
    for (double v : h.sign_changes_per_s) {
      o["duty_sign_changes_per_s"].push_back(v);
      worst = std::fmax(worst, v);
    }
    o["duty_sign_changes_per_s_max"] = worst;
    o["rate_rms_m_s"] = h.rate_rms_m_s;
    o["rate_rms_rad_s"] = h.rate_rms_rad_s;
    return o;
  };
  if (r.hold.duration_s > 0.0) j["hold"] = hold_json(r.hold);
  if (r.holds.duration_s > 0.0) j["holds"] = hold_json(r.holds);
  j["deadline_overruns"] = r.deadline_overruns;
  j["fw_heap_allocs"] = r.fw_heap_allocs;
  j["faults"] = station::fault_names(r.faults_seen);
  // Each injected event judged as stewart_soak judges it: the fault it must raise, by when,
  // and when it was raised; and the faults that no injected event explains.
  const FaultJudgment judged =
      judge_faults(r.injected, r.detected_after_s, r.due_after_s, r.first_faults, r.faults_seen);
  if (!r.injected.empty()) {
    nlohmann::ordered_json events = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < r.injected.size(); ++i) {
      const FaultEvent& e = r.injected[i];
      const EventJudgment& g = judged.events[i];
      nlohmann::ordered_json ev;
      ev["kind"] = to_string(e.kind);
      if (e.channel >= 0) ev["channel"] = e.channel;
      ev["start_s"] = e.start_s;
      ev["duration_s"] = e.duration_s >= 0.0 ? nlohmann::ordered_json(e.duration_s) : nlohmann::ordered_json();
      const nlohmann::ordered_json names = station::fault_names(g.expected_bit >= 0 ? 1U << g.expected_bit : 0U);
      ev["expected"] = names.empty() ? nlohmann::ordered_json() : names[0];
      ev["due_after_s"] = i < r.due_after_s.size() && r.due_after_s[i] >= 0.0 ? nlohmann::ordered_json(r.due_after_s[i])
                                                                              : nlohmann::ordered_json();
      ev["deadline_s"] = g.deadline_s > 0.0 ? nlohmann::ordered_json(g.deadline_s) : nlohmann::ordered_json();
      ev["detected_after_s"] =
          g.detected_after_s >= 0.0 ? nlohmann::ordered_json(g.detected_after_s) : nlohmann::ordered_json();
      ev["first"] = g.first;
      events.push_back(ev);
    }
    j["injected"] = events;
  }
  j["unexpected_faults"] = station::fault_names(judged.unexpected_bits);
  j["final_mode"] = r.final_mode;
  j["non_finite"] = r.non_finite;
  j["rate_bias_error_rad_s"] = r.rate_bias_error_rad_s;
  if (!c.pil_image.empty()) {
    j["fast_tick_insns_max"] = r.fast_tick_insns_max;
    j["slow_step_insns_max"] = r.slow_step_insns_max;
  }
  return j.dump();
}

}  // namespace stewart::sim
