#include "sil/operator_script.hpp"

#include <cmath>

#include "link/stream_feeder.hpp"
#include "model/geometry.hpp"
#include "protocol/link_messages.hpp"
#include "runtime/scenario_ids.hpp"

namespace stewart::sim {
namespace {

using model::Vec6;

constexpr double kTick_s = 1e-3;
constexpr std::uint64_t kHeartbeatTicks = 200;  // a heartbeat every 0.2 s, as a host sends them
// A trajectory is streamed as a host streams it (station::StreamFeeder): points this far
// apart, kept this far ahead of the firmware's time.
constexpr double kStreamSpacing_s = station::StreamFeeder::kStreamSpacing_s;
constexpr double kStreamAhead_s = station::StreamFeeder::kStreamAhead_s;
// After a calibration, the move to the scenario's first pose: on average at most these
// speeds (the goto's peak is 1.5 times its average: 19 mm/s, 70 % of the legs' top speed
// that check_goto allows), at least this long, then this long to settle.
constexpr double kApproachSpeed_m_s = 0.0125;
constexpr double kApproachRate_rad_s = 0.1;
constexpr double kApproachMin_s = 2.0;
constexpr double kApproachSettle_s = 1.0;
// After parameters are set, a controller may be preparing them (FL-LQR redesigns its gain an
// axis per slow step) and refuse to arm (controller_not_ready): the arm is asked again a slow
// step later, at most this many times (1 s; the redesign takes six).
constexpr int kArmTries = 100;
constexpr std::uint64_t kArmRetryTicks = 10;
// A calibrate command the firmware has not started after this many ticks was refused.
constexpr std::uint64_t kCalibrationStartTicks = 100;

double approach_time_s(const Vec6& d) {
  return std::fmax(kApproachMin_s,
                   std::fmax(d.head<3>().norm() / kApproachSpeed_m_s, d.tail<3>().norm() / kApproachRate_rad_s));
}

void send(SimDevices& dev, protocol::MsgType type) { dev.send_command(protocol::make_command(type)); }

}  // namespace

double OperatorScript::calibration_limit_s() {
  return 3.0 * (params::kCalibration.phase_timeout_steps + params::kCalibration.rest_steps) * 0.01 + 5.0;
}

OperatorScript::OperatorScript(const SilConfig& c, const scenarios::Trajectory* traj) : c_(c), traj_(traj) {}

OperatorScript::Next OperatorScript::before_start(std::uint64_t k, double t, runtime::Mode mode,
                                                  const PlantState& truth, control::ReferenceGenerator& gen,
                                                  SimDevices& dev, SilResult& r) {
  const bool streaming = traj_ != nullptr;
  const params::Profile& p = *c_.profile;
  if (c_.calibrate && calibration_ != Calibration::kDone) {
    if (calibration_ == Calibration::kNotAsked && mode == runtime::Mode::idle) {
      protocol::Command cal = protocol::make_command(protocol::MsgType::calibrate);
      cal.calibrate_flags = protocol::kCalibrateSave;
      dev.send_command(cal);
      calibration_ = Calibration::kAsked;
      cal_tick_ = k;
      r.calibration.run = true;
    } else if (calibration_ == Calibration::kAsked && mode == runtime::Mode::calibrate) {
      calibration_ = Calibration::kRunning;
    } else if (calibration_ == Calibration::kRunning && mode != runtime::Mode::calibrate) {
      r.calibration.duration_s = static_cast<double>(k - cal_tick_) * kTick_s;
      const Vec6 off = truth.q - model::home_pose(p.geometry);
      r.calibration.home_error_m = off.head<3>().norm();
      r.calibration.home_error_rad = off.tail<3>().norm();
      calibration_ = Calibration::kDone;
    } else if (calibration_ == Calibration::kAsked && k - cal_tick_ > kCalibrationStartTicks) {
      return Next::kStop;
    }
    if (calibration_ != Calibration::kNotAsked && (k - cal_tick_) % kHeartbeatTicks == 0) {
      send(dev, protocol::MsgType::heartbeat);
    }
    if (calibration_ != Calibration::kDone || mode != runtime::Mode::idle) return Next::kWait;
  }
  // The firmware boots with the EKF; another estimator is selected in IDLE, and the platform
  // initialises again with it (INIT, at rest) before anything else.
  if (!estimator_selected_ && mode == runtime::Mode::idle) {
    estimator_selected_ = true;
    if (c_.estimator != estimation::EstimatorId::ekf) {
      protocol::Command sel = protocol::make_command(protocol::MsgType::select_estimator);
      sel.estimator = static_cast<std::uint8_t>(c_.estimator);
      dev.send_command(sel);
      return Next::kWait;
    }
  }
  // The parameters asked for, in IDLE, once.
  const bool sets = !c_.param_sets.empty();
  if (sets && !params_sent_ && estimator_selected_ && mode == runtime::Mode::idle) {
    for (const SilConfig::ParamSet& set : c_.param_sets) {
      protocol::Command c = protocol::make_command(protocol::MsgType::param_set);
      c.param_id = set.id;
      c.param_value = set.value;
      dev.send_command(c);
    }
    params_sent_ = true;
    return Next::kWait;
  }
  // After sets, the arm is taken when its ack comes (asked again while the controller is
  // not ready). Without them it is sent with what follows in the same tick, as it always was.
  if (sets && arm_sent_ && !armed_) {
    const protocol::Reply* a = dev.reply_to(arm_seq_);
    if (a == nullptr && k >= arm_retry_at_) return Next::kStop;  // never answered
    if (a == nullptr) return Next::kWait;
    if (a->type == protocol::MsgType::ack) {
      armed_ = true;
    } else if (a->reason != protocol::NackReason::controller_not_ready) {
      return Next::kStop;  // its nack is in the replies
    } else if (k < arm_retry_at_) {
      return Next::kWait;
    } else {
      if (++arm_tries_ >= kArmTries) return Next::kStop;
      arm_seq_ = dev.send_command(protocol::make_command(protocol::MsgType::arm));
      arm_retry_at_ = k + kArmRetryTicks;
      return Next::kWait;
    }
  }
  if (!arm_sent_ && estimator_selected_ && mode == runtime::Mode::idle) {
    r.boot_s = t;
    // The firmware boots with FL-LQR; any other is selected, as an operator would.
    if (c_.controller != control::ControllerId::fl_lqr) {
      protocol::Command sel = protocol::make_command(protocol::MsgType::select_controller);
      sel.controller = static_cast<std::uint8_t>(c_.controller);
      dev.send_command(sel);
    }
    arm_seq_ = dev.send_command(protocol::make_command(protocol::MsgType::arm));
    arm_sent_ = true;
    if (sets) {
      arm_retry_at_ = k + kArmRetryTicks;
      return Next::kWait;
    }
    armed_ = true;
  }
  if (armed_ && !approach_decided_) {
    approach_decided_ = true;
    // A calibration leaves the platform at home; the scenarios start at 0.4 m. The
    // operator first moves it to the scenario's first pose, as a user would (the
    // uncalibrated runs keep the paper's experiment: the step from home at t = 0).
    if (r.calibration.run && !streaming && c_.scenario != control::Scenario::hold) {
      const Vec6 to = gen.sample(0.0).q;
      const double move_s = approach_time_s(to - truth.q);
      protocol::Command go = protocol::make_command(protocol::MsgType::goto_pose);
      for (int i = 0; i < 6; ++i) go.pose[i] = static_cast<float>(to(i));
      go.duration_ms = static_cast<std::uint32_t>(std::lround(move_s * 1000.0));
      dev.send_command(go);
      approach_end_ = k + static_cast<std::uint64_t>(std::llround((move_s + kApproachSettle_s) / kTick_s));
      return Next::kWait;
    }
  }
  if (approach_end_ != 0U ? k >= approach_end_ : armed_) {
    if (!streaming) {
      protocol::Command run = protocol::make_command(protocol::MsgType::run_scenario);
      run.scenario = static_cast<std::uint8_t>(runtime::scenario_id(c_.scenario));
      dev.send_command(run);
    }
    return Next::kStart;
  }
  if (approach_end_ != 0U && (approach_end_ - k) % kHeartbeatTicks == 0) send(dev, protocol::MsgType::heartbeat);
  return Next::kWait;
}

void OperatorScript::during(std::uint64_t since_start, double ts, double duration_s, runtime::Mode mode,
                            SimDevices& dev) {
  if (since_start % kHeartbeatTicks == 0) send(dev, protocol::MsgType::heartbeat);
  while (traj_ != nullptr && mode != runtime::Mode::fault && next_point_s_ <= std::fmax(ts, 0.0) + kStreamAhead_s &&
         next_point_s_ <= duration_s) {
    dev.send_command(station::stream_point_at(*traj_, next_point_s_));
    next_point_s_ += kStreamSpacing_s;
  }
}

}  // namespace stewart::sim
