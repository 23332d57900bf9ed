#include "sil/sil_run.hpp"



#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>

#include <nlohmann/json.hpp>

#include "control/fl_lqr.hpp"
#include "devices/sensors.hpp"
#include "model/geometry.hpp"
#include "model/kinematics.hpp"
#include "host_shell.hpp"
#include "protocol/link_frame.hpp"
#include "record/link_recorder.hpp"
#include "params/calibration.hpp"
#include "protocol/link_messages.hpp"
#include "runtime/calibration_routine.hpp"
#include "runtime/faults.hpp"
#include "runtime/firmware.hpp"
#include "runtime/scenario_ids.hpp"
#include "link/stream_feeder.hpp"
#include "trajectory/trajectory.hpp"
#include "link/command_signer.hpp"
#include "link/telemetry_view.hpp"
#include "pil/qemu_target.hpp"
#include "rtl/pl_fastloop_model.hpp"
#include "sil/alloc_counter.hpp"
#include "sil/sim_devices.hpp"
#include "sil/target.hpp"

namespace stewart::sim {
namespace {

using model::Vec6;
using model::Vec12;

constexpr double kTick_s = 1e-3;
constexpr double kBootLimit_s = 5.0;
constexpr double kHoldDuration_s = 10.0;
constexpr double kMetricWindow_s = 1.0;  // docs/architecture.md 9
// A trajectory is streamed as a host streams it (station::StreamFeeder): points this far
// apart, kept this far ahead of the firmware's time.
constexpr double kStreamSpacing_s = station::StreamFeeder::kStreamSpacing_s;
constexpr double kStreamAhead_s = station::StreamFeeder::kStreamAhead_s;
constexpr double kProgressAbove_s = 5.0;   // shorter runs need no progress bar
constexpr std::uint64_t kHeartbeatTicks = 200;  // a heartbeat every 0.2 s, as a host sends them
// After a calibration, the move to the scenario's first pose: on average at most these
// speeds (the goto's peak is 1.5 times its average: 19 mm/s, 70 % of the legs' top speed
// that check_goto allows), at least this long, then this long to settle.
constexpr double kApproachSpeed_m_s = 0.0125;
constexpr double kApproachRate_rad_s = 0.1;
constexpr double kApproachMin_s = 2.0;
constexpr double kApproachSettle_s = 1.0;
double approach_time_s(const Vec6& d) {
  return std::fmax(kApproachMin_s, std::fmax(d.head<3>().norm() / kApproachSpeed_m_s, d.tail<3>().norm() / kApproachRate_rad_s));
}

// Both directions and the way home at their timeout, and the rests: a calibration that takes
// longer is broken.
constexpr double kCalibrationLimit_s =
    3.0 * (params::kCalibration.phase_timeout_steps + params::kCalibration.rest_steps) * 0.01 + 5.0;


std::uint32_t sim_clock(void* ctx) {
  // The host's steady clock in nanoseconds: task timing as a target's cycle counter would.
  (void)ctx;
  return static_cast<std::uint32_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
          .count());
}

// Software in the loop: the firmware object itself, through bsp/host's shell.
class LocalTarget final : public Target {
 public:
  LocalTarget(const params::Profile& p, bsp::HostDevices& dev, bool rtl_fast_loop)
      : fw_(std::make_unique<runtime::Firmware>(p, runtime::Clock{sim_clock, nullptr, 1000})),
        shell_(*fw_, dev, &allocation_count),
        leg_min_m_(p.geometry.leg_min_m) {
    // The local provisioning step a user does once; the shell stores it like a save.
    fw_->provision_key(kSimKeyId, kSimKey, kSimSalt);
    if (rtl_fast_loop) {
      rtl_ = std::make_unique<PlFastLoop>();
      fw_->set_fast_stepper(runtime::FastStepper{&PlFastLoop::step_for_firmware, rtl_.get()});
    }
  }

  bool run_tick(bool run_background) override {
    shell_.run_tick(run_background);
    return true;
  }
  const std::string& error() const override { return error_; }
  runtime::Mode mode() const override { return fw_->mode(); }
  std::uint32_t faults() const override { return fw_->faults(); }
  Vec12 estimate() const override { return fw_->ekf().state(); }
  Vec6 legs_measured_m() const override {
    Vec6 l;
    for (int i = 0; i < 6; ++i) l(i) = leg_min_m_ + fw_->last_fast_outputs().position[i].to_double();
    return l;
  }
  Vec6 force_n() const override { return fw_->force_n(); }
  bool leg_reference_m(Vec6& reference, Vec6& position) const override {
    const fastloop::FastOutputs& o = fw_->last_fast_outputs();
    for (int i = 0; i < 6; ++i) {
      reference(i) = o.reference[i].to_double();
      position(i) = o.position[i].to_double();
    }
    return true;
  }
  std::uint32_t slow_overruns() const override { return fw_->counter(runtime::kSlowOverruns); }
  std::uint64_t heap_allocs() const override { return shell_.fw_heap_allocs(); }
  bool rate_bias(model::Vec3& out) const override {
    if (!fw_->ekf().initialised()) return false;
    out = fw_->ekf().rate_bias_rad_s();
    return true;
  }

 private:
  std::unique_ptr<runtime::Firmware> fw_;  // large: on the heap, not the stack
  std::unique_ptr<PlFastLoop> rtl_;        // --fastloop rtl: the fast step's RTL
  bsp::HostShell shell_;
  double leg_min_m_;
  std::string error_;
};

struct MetricAccumulator {
  double final_t = 0, final_l = 0, rms_t = 0, rms_l = 0;
  double final_pose = 0, final_linear_rate = 0, final_angular_rate = 0;
  int n_final = 0, n_rms = 0;
  double max_error[6] = {};
};

// The hold figures of SilResult: how still the platform stands where it should. Fed every
// tick with the scenario's reference, the true state and the duties applied.
class HoldMeter {
 public:
  void add(const control::Reference& ref, const PlantState& truth, const Vec6& duty, double ts) {
    const bool at_rest = ref.at_rest();
    if (!at_rest || !have_ref_ || ref.q != last_q_) rest_since_s_ = ts;
    have_ref_ = true;
    last_q_ = ref.q;
    if (!at_rest || ts - rest_since_s_ < kHoldSettle_s) {
      if (in_hold_) all_.end_stretch();
      in_hold_ = false;
      return;
    }
    if (!in_hold_) last_ = Sums{};  // a new stretch: the last one is this one
    in_hold_ = true;
    all_.add(truth, duty);
    last_.add(truth, duty);
  }

  void finish(SilResult& r) const {
    all_.finish(r.holds);
    last_.finish(r.hold);
  }

 private:
  struct Sums {
    long ticks = 0;
    int last_sign[6] = {};  // 0 at the start of a stretch: its first push is no reversal
    long reversals[6] = {};
    double rate_sq[6] = {};

    void end_stretch() {
      for (int& sg : last_sign) sg = 0;
    }
    void add(const PlantState& truth, const Vec6& duty) {
      ++ticks;
      for (int i = 0; i < 6; ++i) {
        const int sign = duty(i) > 0.0 ? 1 : (duty(i) < 0.0 ? -1 : 0);
        if (sign == 0) continue;  // a coasting tick is no reversal: the next push is compared
        if (last_sign[i] != 0 && sign != last_sign[i]) ++reversals[i];
        last_sign[i] = sign;
      }
      for (int a = 0; a < 6; ++a) rate_sq[a] += truth.qdot(a) * truth.qdot(a);
    }
    void finish(SilResult::HoldFigures& h) const {
      if (ticks == 0) return;
      h.duration_s = static_cast<double>(ticks) * kTick_s;
      for (int i = 0; i < 6; ++i) h.sign_changes_per_s[i] = static_cast<double>(reversals[i]) / h.duration_s;
      for (int a = 0; a < 6; ++a) {
        const double rms = std::sqrt(rate_sq[a] / static_cast<double>(ticks));
        double& worst = a < 3 ? h.rate_rms_m_s : h.rate_rms_rad_s;
        worst = std::fmax(worst, rms);
      }
    }
  };
  bool have_ref_ = false;
  bool in_hold_ = false;
  Vec6 last_q_ = Vec6::Zero();
  double rest_since_s_ = 0.0;
  Sums all_, last_;
};

void write_csv_header(std::FILE* f) {
  std::fprintf(f, "t");
  const char* axes[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
  for (const char* prefix : {"true_", "est_", "ref_"}) {
    for (const char* a : axes) std::fprintf(f, ",%s%s", prefix, a);
    for (const char* a : axes) std::fprintf(f, ",%s%s_rate", prefix, a);
  }
  for (int i = 0; i < 6; ++i) std::fprintf(f, ",leg%d_true", i);
  for (int i = 0; i < 6; ++i) std::fprintf(f, ",leg%d_meas", i);
  for (int i = 0; i < 6; ++i) std::fprintf(f, ",duty%d", i);
  for (int i = 0; i < 6; ++i) std::fprintf(f, ",force%d", i);
  std::fprintf(f, ",mode,faults,e_t,e_l\n");
}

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
  double next_point_s = 0.0;  // trajectory time of the next point to stream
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
  double duration = c.duration_s > 0.0 ? c.duration_s : (streaming ? traj.end_s() - traj.start_s() : gen.duration_s());
  if (!std::isfinite(duration)) duration = kHoldDuration_s;
  const bool progress = c.progress && duration >= kProgressAbove_s;

  std::FILE* csv = nullptr;
  if (!c.out_dir.empty()) {
    csv = std::fopen((c.out_dir + "/run.csv").c_str(), "w");
    if (csv == nullptr) {
      r.error = "cannot write " + c.out_dir + "/run.csv";
      return r;
    }
    write_csv_header(csv);
  }
  // The link, recorded as stewartctl records it (record/link_recorder.hpp).
  record::LinkRecorder recording(p);
  if (!c.out_dir.empty()) {
    if (!recording.open(c.out_dir + "/run.mcap", "stewart_sim")) {
      r.error = "cannot write " + c.out_dir + "/run.mcap: " + recording.error();
      std::fclose(csv);
      return r;
    }
    dev.tap = &recording;
  }

  // Boot to IDLE, then configure and start as a user would, over the link.
  std::uint64_t k = 0;
  bool started = false;
  std::uint64_t start_tick = 0;
  const std::uint64_t boot_ticks = static_cast<std::uint64_t>(kBootLimit_s / kTick_s);
  MetricAccumulator m;
  HoldMeter hold;
  r.injected = c.faults;
  r.detected_after_s.assign(c.faults.size(), -1.0);
  r.due_after_s.assign(c.faults.size(), -1.0);
  std::vector<double> jammed_leg_m(c.faults.size(), 0.0);
  const model::JointGeometry joints = model::make_geometry(p.geometry);
  const std::uint64_t cal_ticks = c.calibrate ? static_cast<std::uint64_t>(kCalibrationLimit_s / kTick_s) : 0U;
  const std::uint64_t total_limit =
      boot_ticks + cal_ticks + static_cast<std::uint64_t>(std::llround(duration / kTick_s));
  // --calibrate: 0 not asked yet, 1 asked, 2 calibrating, 3 done (back in IDLE).
  int cal_state = 0;
  std::uint64_t cal_tick = 0;
  std::uint64_t approach_end = 0;  // the tick at which the approach to the first pose is over
  int last_progress = -1;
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

    if (!started && c.calibrate && cal_state < 3) {
      const runtime::Mode mode = fw->mode();
      if (cal_state == 0 && mode == runtime::Mode::idle) {
        protocol::Command cal = protocol::make_command(protocol::MsgType::calibrate);
        cal.calibrate_flags = protocol::kCalibrateSave;
        dev.send_command(cal);
        cal_state = 1;
        cal_tick = k;
        r.calibration.run = true;
      } else if (cal_state == 1 && mode == runtime::Mode::calibrate) {
        cal_state = 2;
      } else if (cal_state == 2 && mode != runtime::Mode::calibrate) {
        r.calibration.duration_s = static_cast<double>(k - cal_tick) * kTick_s;
        const Vec6 off = truth.q - model::home_pose(p.geometry);
        r.calibration.home_error_m = off.head<3>().norm();
        r.calibration.home_error_rad = off.tail<3>().norm();
        cal_state = 3;
      } else if (cal_state == 1 && k - cal_tick > 100U) {
        break;  // never started: the nack is reported below
      }
      if (cal_state >= 1 && (k - cal_tick) % kHeartbeatTicks == 0) {
        dev.send_command(protocol::make_command(protocol::MsgType::heartbeat));
      }
      if (cal_state < 3 || mode != runtime::Mode::idle) continue;
    }
    if (!started && approach_end == 0U && fw->mode() == runtime::Mode::idle) {
      r.boot_s = t;
      if (c.kinematic) {
        protocol::Command sel = protocol::make_command(protocol::MsgType::select_controller);
        sel.controller = static_cast<std::uint8_t>(protocol::ControllerId::kinematic);
        dev.send_command(sel);
      }
      dev.send_command(protocol::make_command(protocol::MsgType::arm));
      // A calibration leaves the platform at home; the scenarios start at 0.4 m. The
      // operator first moves it to the scenario's first pose, as a user would (the
      // uncalibrated runs keep the paper's experiment: the step from home at t = 0).
      if (r.calibration.run && !streaming && c.scenario != control::Scenario::hold) {
        const Vec6 to = gen.sample(0.0).q;
        const double move_s = approach_time_s(to - truth.q);
        protocol::Command go = protocol::make_command(protocol::MsgType::goto_pose);
        for (int i = 0; i < 6; ++i) go.pose[i] = static_cast<float>(to(i));
        go.duration_ms = static_cast<std::uint32_t>(std::lround(move_s * 1000.0));
        dev.send_command(go);
        approach_end = k + static_cast<std::uint64_t>(std::llround((move_s + kApproachSettle_s) / kTick_s));
        continue;
      }
    }
    if (!started && (approach_end != 0U ? k >= approach_end : fw->mode() == runtime::Mode::idle)) {
      if (!streaming) {
        protocol::Command run = protocol::make_command(protocol::MsgType::run_scenario);
        run.scenario = static_cast<std::uint8_t>(runtime::scenario_id(c.scenario));
        dev.send_command(run);
      }
      // The firmware holds the pose it is at when the scenario starts (its estimate), not
      // home: after a calibration, which ends at home, the two differ by what the homing
      // left (a fraction of a millimetre). The metrics' hold reference is the true pose then.
      if (!streaming && c.scenario == control::Scenario::hold) gen.start(c.scenario, truth.q);
      started = true;
      start_tick = k + 1;  // the commands are handled in the next millisecond
      continue;
    }
    if (!started) {
      if (approach_end != 0U && (approach_end - k) % kHeartbeatTicks == 0) {
        dev.send_command(protocol::make_command(protocol::MsgType::heartbeat));
      }
      continue;
    }
    if ((k - start_tick) % kHeartbeatTicks == 0) dev.send_command(protocol::make_command(protocol::MsgType::heartbeat));

    // A streamed trajectory: points a little ahead of the firmware, as a host would send,
    // until the platform faults (a host stops there too: a faulted firmware refuses them).
    while (streaming && fw->mode() != runtime::Mode::fault && next_point_s <= std::fmax(ts, 0.0) + kStreamAhead_s &&
           next_point_s <= duration) {
      dev.send_command(station::stream_point_at(traj, next_point_s));
      next_point_s += kStreamSpacing_s;
    }

    // When each fault became detectable: any at once but a stall, which is due once the
    // firmware asks its leg to move stall_due_error_m (the fast loop's reference that far
    // from the leg), or, on a target that does not show its fast loop, once the scenario's
    // reference takes the leg that far from where it jammed.
    for (std::size_t i = 0; i < c.faults.size(); ++i) {
      const FaultEvent& e = c.faults[i];
      if (r.due_after_s[i] >= 0.0 || ts < e.start_s) continue;
      if (e.kind != FaultKind::stall) {
        r.due_after_s[i] = 0.0;
        continue;
      }
      if (jammed_leg_m[i] == 0.0) jammed_leg_m[i] = truth.legs_m(e.channel);
      Vec6 leg_ref, leg_pos;
      double asked_m = 0.0;
      if (fw->leg_reference_m(leg_ref, leg_pos)) {
        asked_m = leg_ref(e.channel) - leg_pos(e.channel);
      } else {
        const control::Reference ref_legs = streaming ? traj.sample(traj.start_s() + ts) : gen.sample(ts);
        model::Legs asked;
        model::inverse_kinematics(joints, ref_legs.q, asked);
        asked_m = asked.length_m(e.channel) - jammed_leg_m[i];
      }
      if (std::fabs(asked_m) >= stall_due_error_m()) r.due_after_s[i] = ts - e.start_s;
    }
    // Fault detection times.
    for (std::size_t i = 0; i < c.faults.size(); ++i) {
      const int bit = expected_fault_bit(c.faults[i]);
      if (bit >= 0 && r.detected_after_s[i] < 0.0 && ts >= c.faults[i].start_s &&
          (fw->faults() & (1U << bit)) != 0U) {
        r.detected_after_s[i] = ts - c.faults[i].start_s;
      }
    }

    const control::Reference ref_now = streaming ? traj.sample(traj.start_s() + ts) : gen.sample(ts);
    hold.add(ref_now, truth, dev.duty(), ts);

    // Metrics at every slow step, against the scenario's own reference (not the
    // firmware's, which becomes a hold when it faults), sampled on the same time base.
    if ((k + 1) % static_cast<std::uint64_t>(params::kFastLoop.ticks_per_slow_step) != 0) continue;
    const control::Reference& ref = ref_now;
    Vec12 xi;
    xi << truth.q, truth.qdot;
    const Vec12 xi_hat = fw->estimate();
    const double e_t = control::state_error(xi, ref).norm();
    const Vec12 est_err = xi_hat - xi;
    const double e_l = est_err.norm();
    if (!xi.allFinite() || !xi_hat.allFinite()) r.non_finite = true;
    if (ts >= duration - kMetricWindow_s) {
      m.final_t += e_t;
      m.final_l += e_l;
      m.final_pose += est_err.head<6>().norm();
      m.final_linear_rate += est_err.segment<3>(6).norm();
      m.final_angular_rate += est_err.tail<3>().norm();
      ++m.n_final;
    }
    if (ts >= kMetricWindow_s) {
      m.rms_t += e_t * e_t;
      m.rms_l += e_l * e_l;
      ++m.n_rms;
      const Vec12 err = control::state_error(xi, ref);
      for (int a = 0; a < 6; ++a) m.max_error[a] = std::fmax(m.max_error[a], std::fabs(err(a)));
    }
    if (csv != nullptr) {
      std::fprintf(csv, "%.3f", ts);
      for (int i = 0; i < 12; ++i) std::fprintf(csv, ",%.7g", xi(i));
      for (int i = 0; i < 12; ++i) std::fprintf(csv, ",%.7g", xi_hat(i));
      for (int i = 0; i < 6; ++i) std::fprintf(csv, ",%.7g", ref.q(i));
      for (int i = 0; i < 6; ++i) std::fprintf(csv, ",%.7g", ref.qdot(i));
      for (int i = 0; i < 6; ++i) std::fprintf(csv, ",%.7g", truth.legs_m(i));
      const Vec6 legs_meas = fw->legs_measured_m();
      for (int i = 0; i < 6; ++i) std::fprintf(csv, ",%.7g", legs_meas(i));
      for (int i = 0; i < 6; ++i) std::fprintf(csv, ",%.5g", dev.duty()(i));
      for (int i = 0; i < 6; ++i) std::fprintf(csv, ",%.5g", fw->force_n()(i));
      std::fprintf(csv, ",%s,%u,%.6g,%.6g\n", runtime::to_string(fw->mode()), fw->faults(), e_t, e_l);
    }
    if (progress) {
      const int pct = static_cast<int>(100.0 * ts / duration);
      if (pct != last_progress) {
        last_progress = pct;
        std::fprintf(stderr, "\r[%-50s] %3d%% %5.1f / %.0f s", std::string(static_cast<std::size_t>(pct / 2), '#').c_str(),
                     pct, ts, duration);
      }
    }
  }
  if (progress) std::fprintf(stderr, "\n");
  if (csv != nullptr) std::fclose(csv);
  dev.tap = nullptr;
  if (recording.is_open() && !recording.close() && r.error.empty()) r.error = "run.mcap: " + recording.error();

  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  r.sim_s = started ? static_cast<double>(k - start_tick) * kTick_s : 0.0;
  r.rtf = r.wall_s > 0.0 ? (r.boot_s + r.sim_s) / r.wall_s : 0.0;
  r.e_t_final = m.n_final > 0 ? m.final_t / m.n_final : 0.0;
  r.e_l_final = m.n_final > 0 ? m.final_l / m.n_final : 0.0;
  if (m.n_final > 0) {
    r.e_l_final_parts.pose = m.final_pose / m.n_final;
    r.e_l_final_parts.linear_rate = m.final_linear_rate / m.n_final;
    r.e_l_final_parts.angular_rate = m.final_angular_rate / m.n_final;
  }
  r.e_t_rms = m.n_rms > 0 ? std::sqrt(m.rms_t / m.n_rms) : 0.0;
  r.e_l_rms = m.n_rms > 0 ? std::sqrt(m.rms_l / m.n_rms) : 0.0;
  for (int a = 0; a < 6; ++a) r.max_error[a] = m.max_error[a];
  hold.finish(r);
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
  if (r.calibration.run && cal_state < 3) {
    r.error = "the calibration did not finish (mode " + r.final_mode + ")";
  } else if (r.calibration.run && r.calibration.phase != "passed") {
    r.error = "the calibration ended " + r.calibration.phase + " (" + r.calibration.reason + ")";
  }
  if (!r.error.empty()) return r;
  if (!started) {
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
  j["scenario"] = !c.trajectory_text.empty() ? c.trajectory_name
                 : c.trajectory_file.empty()  ? std::string(control::to_string(c.scenario))
                                              : c.trajectory_file;
  j["controller"] = c.kinematic ? "kinematic" : "fl-lqr";
  j["profile"] = c.profile->name;
  j["seed"] = c.seed;
  j["target"] = c.pil_image.empty() ? "sil" : "pil";
  j["fastloop"] = c.rtl_fast_loop ? "rtl" : "cpu";
  if (!c.ideal.empty()) j["ideal"] = c.ideal;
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
  const FaultJudgment judged = judge_faults(r.injected, r.detected_after_s, r.due_after_s, r.first_faults, r.faults_seen);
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
      ev["detected_after_s"] = g.detected_after_s >= 0.0 ? nlohmann::ordered_json(g.detected_after_s) : nlohmann::ordered_json();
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
