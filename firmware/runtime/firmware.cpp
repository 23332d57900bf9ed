#include "runtime/firmware.hpp"

#include <cmath>
#include <cstring>

#include "control/lqr.hpp"
#include "model/geometry.hpp"
#include "model/kinematics.hpp"
#include "params/fastloop.hpp"
#include "runtime/scenario_ids.hpp"
#include "runtime/tick_path.hpp"

namespace stewart::runtime {
namespace {

using protocol::MsgType;
using protocol::NackReason;

constexpr const params::FastLoop& kFast = params::kFastLoop;
constexpr double kTick_s = 1.0 / kFast.tick_hz;

constexpr std::uint32_t fast_fault_bits(const fastloop::FastOutputs& o) noexcept {
  return (static_cast<std::uint32_t>(o.open_pot) << kFaultPotOpen0) |
         (static_cast<std::uint32_t>(o.tracking) << kFaultTracking0) |
         (o.stale_setpoint ? fault_mask(kFaultStaleSetpoint) : 0U);
}

model::Vec6 to_vec6(const float (&v)[6]) noexcept {
  model::Vec6 out;
  for (int i = 0; i < 6; ++i) out(i) = static_cast<double>(v[i]);
  return out;
}

}  // namespace

const char* to_string(Mode m) noexcept {
  switch (m) {
    case Mode::boot: return "boot";
    case Mode::init: return "init";
    case Mode::idle: return "idle";
    case Mode::run: return "run";
    case Mode::fault: return "fault";
    case Mode::calibrate: return "calibrate";
  }
  return "unknown";
}

static_assert(protocol::kParamPageSize <= protocol::kLinkMaxPayload, "a parameter page fits a frame");

Firmware::Firmware(const params::Profile& profile, const Clock& clock) noexcept
    : clock_(clock), fast_state_(fastloop::initial_fast_state()), profile_(profile), params_(profile),
      dynamics_(model::make_dynamics_model(profile)), actuator_map_(control::make_actuator_map(profile)),
      limits_(make_command_limits(profile)), leg_min_m_(profile.geometry.leg_min_m), dt_s_(profile.dt_s),
      estimators_(estimator_setup()), controllers_(profile) {
  fast_state_.tune = fastloop::tuning_of(fastloop::make_fast_config(params_.values().fast));
  generator_.start(control::Scenario::hold, model::home_pose(profile.geometry));
  reference_ = generator_.sample(0.0);
}

Mode Firmware::mode() const noexcept {
  if (faults() != 0U) return Mode::fault;
  return static_cast<Mode>(mode_.load(std::memory_order_acquire));
}

std::uint32_t Firmware::counter(Counter c) const noexcept {
  return counters_tick_[c].load(std::memory_order_relaxed) + counters_bg_[c];
}

void Firmware::count(Counter c, std::uint32_t n) noexcept { counters_bg_[c] += n; }

// ---- the tick -------------------------------------------------------------------------

STEWART_TICK_CODE TickOutputs Firmware::on_tick(const TickInputs& in) noexcept {
  const std::uint32_t t0 = clock_.now(clock_.ctx);
  const std::uint32_t k = tick_.load(std::memory_order_relaxed) + 1U;
  tick_.store(k, std::memory_order_release);
  const auto bump = [this](Counter c) {
    counters_tick_[c].store(counters_tick_[c].load(std::memory_order_relaxed) + 1U, std::memory_order_relaxed);
  };

  // New tuning (calibration, gains, ...) replaces the old whole, here between two steps.
  const bool retuned = tuning_box_.take(fast_state_.tune, tuning_seq_seen_);
  if (retuned) fastloop::rebase_stall_windows(fast_state_);
  // Looked at before it is taken: the exchange is a load-store loop, the load one instruction.
  bool cleared = false;
  if (clear_requested_.load(std::memory_order_relaxed) && clear_requested_.exchange(false, std::memory_order_acq_rel)) {
    fastloop::clear_fast_faults(fast_state_);
    cleared = true;
    overruns_in_a_row_ = 0;
    faults_.store(0U, std::memory_order_release);
  }

  // Faults the tick itself detects come first, so this tick's duties are already off.
  const Mode stored = static_cast<Mode>(mode_.load(std::memory_order_acquire));
  if ((stored == Mode::idle || stored == Mode::run) &&
      k - last_imu_tick_.load(std::memory_order_acquire) > static_cast<std::uint32_t>(kFast.imu_timeout_ticks)) {
    raise(fault_mask(kFaultImuTimeout));
  }
  // k % ticks_per_slow_step == 0, counted down rather than divided.
  const bool due = --ticks_to_slow_ == 0;
  if (due) ticks_to_slow_ = kFast.ticks_per_slow_step;
  if (due) {
    if (slow_due_.load(std::memory_order_acquire) || slow_running_.load(std::memory_order_acquire)) {
      bump(kSlowOverruns);
      if (++overruns_in_a_row_ >= kFast.slow_overruns_to_fault) raise(fault_mask(kFaultSlowOverrun));
    } else {
      overruns_in_a_row_ = 0;
    }
  }

  // A member, not a zero-initialised local: its setpoint is read only when has_setpoint, and
  // the rest is written here every tick (this saves a memset in every tick).
  // Its codes are not copied in: the step reads the shell's.
  fastloop::FastInputs& fin = fast_in_;
  fin.run = stored == Mode::run && faults() == 0U;
  fin.has_setpoint = setpoint_box_.take(fin.setpoint, setpoint_seq_seen_);
  if (stepper_.step == nullptr) {
    fastloop::fast_step_built_in(fast_state_, in.adc_code, fin, fast_out_);
  } else {
    stepper_.step(stepper_.ctx, fast_state_, in.adc_code, fin, fast_out_, cleared, retuned);
  }
  const std::uint32_t fast_faults = fast_fault_bits(fast_out_);
  if (fast_faults != 0U) raise(fast_faults);
  if (fast_out_.invalid_code != 0U) bump(kInvalidAdcTicks);
  invalid_codes_now_.store(fast_out_.invalid_code, std::memory_order_release);

  TickOutputs out{};
  out.faults = faults();
  if (stored == Mode::calibrate) {
    // Open loop: the routine's duties, while the fast loop above follows the legs and
    // still watches the pots.
    cal_duty_box_.take(cal_duty_, cal_duty_seq_seen_);
    out.drives_enabled = out.faults == 0U;
    for (int i = 0; i < fastloop::kChannels; ++i) out.duty_q15[i] = out.drives_enabled ? cal_duty_.duty_q15[i] : 0;
  } else {
    out.drives_enabled = fin.run && out.faults == 0U;
#pragma GCC unroll fastloop::kChannels
    for (int i = 0; i < fastloop::kChannels; ++i) {
      out.duty_q15[i] = out.drives_enabled ? static_cast<std::int16_t>(fast_out_.duty[i].raw()) : 0;
    }
  }

  if (due) {
    LegSample s;  // every field but (below) the codes is written
    s.tick = k;
    s.primed = fast_out_.primed;
#pragma GCC unroll fastloop::kChannels
    for (int i = 0; i < fastloop::kChannels; ++i) {
      s.stroke[i] = fast_out_.position[i];
      s.duty_q15[i] = out.duty_q15[i];
    }
    // The raw codes only for the calibration routine (left stale otherwise: in RUN this
    // is the longest tick, make pil).
    if (stored == Mode::calibrate) {
      for (int i = 0; i < fastloop::kChannels; ++i) s.adc_code[i] = in.adc_code[i];
    }
    s.fast_last = fast_stats_.last;
    s.fast_max = fast_stats_.max;
    legs_box_.post(s);
    slow_due_tick_.store(k, std::memory_order_release);
    slow_due_.store(true, std::memory_order_release);
  }
  fast_stats_.record(elapsed(t0));
  return out;
}

// ---- the slow step --------------------------------------------------------------------

void Firmware::run_pending() noexcept {
  if (!slow_due_.load(std::memory_order_acquire)) return;
  slow_running_.store(true, std::memory_order_release);
  slow_due_.store(false, std::memory_order_release);
  const std::uint32_t t0 = clock_.now(clock_.ctx);
  const std::uint32_t due_tick = slow_due_tick_.load(std::memory_order_acquire);
  if (tick_count() - due_tick > 1U) count(kSlowSlips);
  hook(kHookStepStarted);
  legs_box_.take(legs_, legs_seq_seen_);
  if (mode_.load(std::memory_order_acquire) == static_cast<std::uint8_t>(Mode::boot)) {
    mode_.store(static_cast<std::uint8_t>(Mode::init), std::memory_order_release);
  }
  hook(kHookLegsTaken);
  step_estimator(legs_);
  hook(kHookEstimated);
  watch_link();
  step_calibration();
  step_controller(due_tick);
  hook(kHookControlled);
  sync_counters();
  send_telemetry();
  // Every kTimingPeriodSteps-th step (slow_stats_ counts the steps before this one).
  if ((slow_stats_.runs + 1U) % static_cast<std::uint32_t>(params::kTimingPeriodSteps) == 0U) send_timing();
  if ((slow_stats_.runs + 1U) % static_cast<std::uint32_t>(params::kFramesPeriodSteps) ==
      static_cast<std::uint32_t>(params::kFramesPeriodSteps / 2)) {
    send_frames();
  }
  hook(kHookTelemetrySent);
  const std::uint32_t slow_counts = elapsed(t0);
  slow_stats_.record(slow_counts);
  slow_run_.record_ns(ns_of(slow_counts));
  hook(kHookStepTimed);
  slow_running_.store(false, std::memory_order_release);
}

void Firmware::step_estimator(const LegSample& legs) noexcept {
  const bool legs_valid = legs.primed == 0x3FU;
  estimation::Measurements z;
  for (int i = 0; i < fastloop::kChannels; ++i) z.legs_m(i) = static_cast<double>(leg_length_m(legs, i));
  z.has_legs = legs_valid;
  if (legs_valid) last_legs_m_ = z.legs_m;
  if (euler_new_) {
    for (int i = 0; i < 3; ++i) z.euler_rad(i) = static_cast<double>(last_euler_.value[i]) * model::kDegToRad;
    z.has_euler = true;
  }
  if (gyro_frames_ > 0) {
    for (int i = 0; i < 3; ++i) z.body_rate_rad_s(i) = gyro_sum_[i] / gyro_frames_;
    z.rate_frames = gyro_frames_;
    z.has_rates = true;
  }
  euler_new_ = false;
  for (double& v : gyro_sum_) v = 0.0;
  gyro_frames_ = 0;

  const Mode m = mode();
  if (!estimators_.initialised()) {
    if (m == Mode::init && legs_valid && euler_seen_) {
      model::Vec3 euler;
      for (int i = 0; i < 3; ++i) euler(i) = static_cast<double>(last_euler_.value[i]) * model::kDegToRad;
      if (estimators_.init(z.legs_m, euler) == estimation::EstimatorInit::fk_failed) raise(fault_mask(kFaultFk));
    }
    return;
  }
  estimators_.predict(accel_cmd_);
  hook(kHookEkfPredicted);
  estimators_.update(z);
  if (estimators_.fault()) raise(fault_mask(kFaultEkf));
  if (m == Mode::init && !estimators_.learning_imu_offsets()) {
    // A gyro noisier than the estimator is set for would be fused as motion: named here,
    // before anything moves, rather than met as an estimate off its figures later.
    if (estimators_.rate_noise_ratio() > params::kMaxRateNoiseRatio) {
      raise(fault_mask(kFaultImuNoisy));
      return;
    }
    mode_.store(static_cast<std::uint8_t>(Mode::idle), std::memory_order_release);
  }
}

void Firmware::step_controller(std::uint32_t due_tick) noexcept {
  const Mode m = mode();
  const model::Vec12& xi = estimators_.state();
  const bool tracking = m == Mode::run && estimators_.initialised();
  const double t = tracking ? static_cast<double>(due_tick - reference_start_tick_) * kTick_s : 0.0;
  if (tracking) reference_ = sample_reference(t);
  const control::ControlInputs in{xi,
                                  estimators_.covariance(),
                                  reference_,
                                  control::ReferencePreview(generator_, t, user_reference_ ? &frames_ : nullptr),
                                  last_legs_m_,
                                  dynamics_,
                                  actuator_map_,
                                  dt_s_,
                                  params_.values().controllers};
  if (!tracking) {
    // Not tracking: the reference is wherever the estimate is, at rest, and every
    // controller follows, so that tracking starts from there.
    offboard_.end();
    controllers_.follow(in);
    reference_ = control::Reference{due_tick * kTick_s, xi.head<6>(), model::Vec6::Zero(), model::Vec6::Zero()};
    accel_cmd_.setZero();
    force_n_.setZero();
    return;
  }
  if (offboard_.active()) {
    step_offboard(due_tick, in);
    return;
  }
  control::LegCommand cmd{};
  control::ControlOutputs out{cmd, accel_cmd_, force_n_};
  controllers_.step(controller_, in, out);
  hook(kHookControlComputed);
  if (!cmd.valid) return;
  post_legs(cmd);
}

control::Reference Firmware::sample_reference(double t_s) noexcept {
  const control::Reference r = generator_.sample(t_s);
  return user_reference_ ? control::to_platform(frames_, r) : r;
}

void Firmware::step_offboard(std::uint32_t due_tick, const control::ControlInputs& in) noexcept {
  const model::Vec12& xi = estimators_.state();
  const double t = due_tick * kTick_s;
  accel_cmd_.setZero();
  if (!offboard_.fresh(due_tick, static_cast<std::uint32_t>(params_.values().offboard_timeout_ms))) {
    // From where the platform is and how it moves, to rest: the link-loss stop's ramp.
    count(kOffboardStops, 1);
    offboard_.end();
    reference_ = control::Reference{t, xi.head<6>(), xi.tail<6>(), model::Vec6::Zero()};
    force_n_.setZero();
    begin_soft_stop();
    return;
  }
  // Telemetry's reference, and where a hold that ends offboard control holds: the pose
  // commanded, or (joint space) the estimate.
  model::Vec6 q, qdot;
  if (offboard_.pose(q, qdot)) {
    reference_ = control::Reference{t, q, qdot, model::Vec6::Zero()};
  } else {
    reference_ = control::Reference{t, xi.head<6>(), model::Vec6::Zero(), model::Vec6::Zero()};
  }
  // Every controller follows, so that the platform's own takes over from here.
  controllers_.follow(in);
  force_n_ = offboard_.force_n();
  post_legs(offboard_.legs());
  offboard_.applied(due_tick);
}

OffboardLimits Firmware::offboard_limits() const noexcept {
  const params::RuntimeParams& v = params_.values();
  return OffboardLimits{limits_, profile_.control.force_limit_n, static_cast<std::uint32_t>(v.offboard_max_age_ms),
                        static_cast<std::uint32_t>(v.offboard_timeout_ms)};
}

void Firmware::post_legs(const control::LegCommand& cmd) noexcept {
  fastloop::Setpoint sp{};
  for (int i = 0; i < fastloop::kChannels; ++i) {
    sp.target[i] = fx::from_double<fastloop::Position>(cmd.target_m(i) - leg_min_m_);
    sp.rate[i] = fx::from_double<fastloop::Velocity>(cmd.rate_m_s(i));
    sp.duty_ff[i] = fx::from_double<fastloop::Duty>(cmd.duty_ff(i));
  }
  setpoint_box_.post(sp, [this](std::size_t step) { hook(kPostHookBase + static_cast<int>(step)); });
}

void Firmware::watch_link() noexcept {
  const Mode m = mode();
  if (m != Mode::run && m != Mode::calibrate) {
    link_watch_.disarm();
    return;
  }
  const std::uint32_t now = tick_count();
  switch (link_watch_.step(now, static_cast<std::uint32_t>(params_.values().link_loss_timeout_ms))) {
    case LinkWatchdog::Action::begin_stop:
      link_loss_ms_ = now;
      if (m == Mode::calibrate) {
        // The open-loop drive is slow: stopping it at once is the soft stop.
        link_watch_.disarm();
        raise(fault_mask(kFaultLinkLoss));
        cal_routine_.abort(CalReason::link_lost);
        end_calibration();
        break;
      }
      begin_soft_stop();
      break;
    case LinkWatchdog::Action::finish_stop:
      mode_.store(static_cast<std::uint8_t>(Mode::idle), std::memory_order_release);
      raise(fault_mask(kFaultLinkLoss));
      break;
    case LinkWatchdog::Action::none: break;
  }
}

// From the reference's pose and rate to rest over the ramp, along the stream's Hermite
// segment: the stop point lies half a ramp's travel ahead (a linear fall of the rate, whose
// constant deceleration both points carry: the model-based controllers' feed-forward), or
// where it is if that point is not a pose the platform can hold (the Hermite's own ramp
// then, its deceleration left to the feedback).
void Firmware::begin_soft_stop() noexcept {
  const double ramp_s = LinkWatchdog::kStopRampMs * 1e-3;
  const model::Vec6 from = reference_.q;
  const model::Vec6 rate = reference_.qdot;
  model::Vec6 to = from + rate * (ramp_s / 2.0);
  model::Vec6 decel = -rate / ramp_s;
  if (check_pose(limits_, to) != NackReason::none) {
    to = from;
    decel.setZero();
  }
  start_reference(control::Scenario::stream, from, false);
  generator_.push(control::Reference{0.0, from, rate, decel});
  generator_.push(control::Reference{ramp_s, to, model::Vec6::Zero(), decel});
}

// Where the calibration leaves each leg: its length at the home pose, on its stroke.
void Firmware::home_stroke_fraction(double (&out)[fastloop::kChannels]) const noexcept {
  model::Legs legs;
  model::inverse_kinematics(dynamics_.geometry, model::home_pose(profile_.geometry), legs);
  const double stroke_m = profile_.geometry.leg_max_m - profile_.geometry.leg_min_m;
  for (int i = 0; i < fastloop::kChannels; ++i) out[i] = (legs.length_m(i) - leg_min_m_) / stroke_m;
}

void Firmware::step_calibration() noexcept {
  if (!cal_routine_.running()) return;
  if (faults() != 0U) {
    cal_routine_.abort(CalReason::fault);
    end_calibration();
    return;
  }
  CalDuty d;
  cal_routine_.step(legs_.adc_code, d);
  cal_duty_box_.post(d);
  if (!cal_routine_.running()) end_calibration();
}

// However it ended: the drives off, the estimator to start again, and a pass applied (and
// saved when asked).
void Firmware::end_calibration() noexcept {
  cal_duty_box_.post(CalDuty{});
  link_watch_.disarm();
  estimators_.restart(estimator_setup());
  mode_.store(static_cast<std::uint8_t>(Mode::init), std::memory_order_release);
  if (cal_routine_.phase() != CalPhase::passed) return;
  std::uint16_t retracted[kCalLegs];
  std::uint16_t extended[kCalLegs];
  for (int i = 0; i < kCalLegs; ++i) {
    retracted[i] = cal_routine_.retracted_code(i);
    extended[i] = cal_routine_.extended_code(i);
  }
  if (params_.set_calibration(retracted, extended) != NackReason::none) {
    cal_routine_.mark(CalReason::inconsistent);
    return;
  }
  adopt_param_values();
  if (!cal_save_) return;
  request_save(false, MsgType::calibrate, 0);
  cal_saving_ = save_.pending();
  if (!save_.pending()) cal_routine_.mark(CalReason::storage_failed);
}

void Firmware::sync_counters() noexcept {
  const protocol::HfiCounters& imu = imu_.counters();
  counters_bg_[kImuCrcErrors] = imu.crc_errors;
  counters_bg_[kImuBytesSkipped] = imu.bytes_skipped;
  counters_bg_[kImuFrames] = imu.frames;
  const estimation::EstimatorHealth health = estimators_.health();
  counters_bg_[kGatedLegs] = health.gated_legs;
  counters_bg_[kGatedEuler] = health.gated_euler;
  counters_bg_[kGatedRates] = health.gated_rates;
  counters_bg_[kEkfReanchors] = health.reanchors;
  const protocol::LinkCounters& link = link_.counters();
  counters_bg_[kLinkFrames] = link.frames;
  counters_bg_[kLinkCrcErrors] = link.crc_errors;
  counters_bg_[kLinkMalformed] = link.malformed + link.oversized;
}

void Firmware::send_telemetry() noexcept {
  protocol::Telemetry t{};
  t.seq = tx_seq_++;
  t.time_ms = legs_.tick;
  t.mode = static_cast<std::uint8_t>(mode());
  t.controller = static_cast<std::uint8_t>(controller_);
  t.estimator = static_cast<std::uint8_t>(estimators_.selected());
  t.scenario = static_cast<std::uint8_t>(scenario_);
  t.faults = faults();
  const model::Vec12& xi = estimators_.state();
  for (int i = 0; i < 12; ++i) t.estimate[i] = static_cast<float>(xi(i));
  for (int i = 0; i < 6; ++i) {
    t.reference[i] = static_cast<float>(reference_.q(i));
    t.reference[6 + i] = static_cast<float>(reference_.qdot(i));
    t.legs_m[i] = leg_length_m(legs_, i);
    t.duty_q15[i] = legs_.duty_q15[i];
    t.force_n[i] = static_cast<float>(force_n_(i));
  }
  static_assert(protocol::kTelemetryCounters == kCounterCount, "telemetry carries every counter");
  for (std::uint32_t c = 0; c < kCounterCount; ++c) t.counters[c] = counter(static_cast<Counter>(c));
  t.fast_last_ns = ns_of(legs_.fast_last);
  t.fast_max_ns = ns_of(legs_.fast_max);
  t.slow_last_ns = ns_of(slow_stats_.last);
  t.slow_max_ns = ns_of(slow_stats_.max);
  t.link_flags = static_cast<std::uint8_t>((keys_.has_key() ? protocol::kLinkFlagKey : 0U) |
                                           (keys_.insecure() ? protocol::kLinkFlagInsecure : 0U) |
                                           (link_watch_.stopping() ? protocol::kLinkFlagStopping : 0U) |
                                           (keys_.session_stored() ? protocol::kLinkFlagSessionStored : 0U));
  t.link_loss_ms = link_loss_ms_;
  t.heartbeat_age_ms = link_watch_.age_ms(tick_count());
  t.param_load = static_cast<std::uint8_t>(params_.load_result());
  t.params_unsaved = params_.unsaved() ? 1U : 0U;
  t.param_seq = params_.seq();
  t.session = keys_.session();
  t.offboard_frame_ms = offboard_.applied_frame_ms();
  t.offboard_arrival_ms = offboard_.arrival_ms();
  t.offboard_latency_ms = offboard_.latency_ms();
  t.cal_phase = static_cast<std::uint8_t>(cal_routine_.phase());
  t.cal_reason = static_cast<std::uint8_t>(cal_routine_.reason());
  t.cal_stopped = cal_routine_.stopped();
  for (int i = 0; i < kCalLegs; ++i) {
    t.cal_result[i] = static_cast<std::uint8_t>(cal_routine_.result(i));
    t.cal_retracted[i] = cal_routine_.retracted_code(i);
    t.cal_extended[i] = cal_routine_.extended_code(i);
  }
  std::uint8_t payload[protocol::kTelemetrySize];
  const std::size_t n = protocol::encode_telemetry(t, payload, sizeof payload);
  send(payload, n);
}

void Firmware::send_frames() noexcept {
  protocol::Frames f{};
  f.seq = tx_seq_++;
  f.time_ms = legs_.tick;
  model::frame_values(frames_.params(), f.frames);
  std::uint8_t payload[protocol::kFramesSize];
  const std::size_t n = protocol::encode_frames(f, payload, sizeof payload);
  if (n != 0U) send(payload, n);
}

void Firmware::send_timing() noexcept {
  static_assert(protocol::kTimingBuckets == kTimingBuckets, "the timing message carries every bucket");
  protocol::Timing t{};
  t.seq = tx_seq_++;
  t.time_ms = legs_.tick;
  const auto copy = [](const TimingSnapshot& s, protocol::TimingField& f) {
    f.count = s.count;
    f.max_ns = s.max_ns;
    for (int k = 0; k < kTimingBuckets; ++k) f.bucket[k] = s.bucket[k];
  };
  if (tick_lateness_ != nullptr) {
    t.tick_measured = 1;
    copy(tick_lateness_->snapshot(), t.tick_late);
  }
  copy(slow_run_.snapshot(), t.slow_run);
  std::uint8_t payload[protocol::kTimingSize];
  send(payload, protocol::encode_timing(t, payload, sizeof payload));
}

// ---- bytes in and out -----------------------------------------------------------------

void Firmware::on_imu_bytes(const std::uint8_t* data, std::size_t n) noexcept {
  if (data == nullptr) return;
  imu_.feed(data, n, [this](const protocol::HfiFrame& f) {
    for (float v : f.value) {
      if (!std::isfinite(v)) return;  // a frame with a good CRC but no number: dropped
    }
    if (f.type == protocol::HfiFrame::Type::euler) {
      last_euler_ = f;
      euler_new_ = true;
      euler_seen_ = true;
    } else {
      for (int i = 0; i < 3; ++i) gyro_sum_[i] += static_cast<double>(f.value[i]);
      ++gyro_frames_;
    }
    last_imu_tick_.store(tick_.load(std::memory_order_acquire), std::memory_order_release);
  });
}

void Firmware::on_link_bytes(const std::uint8_t* data, std::size_t n) noexcept {
  if (data == nullptr) return;
  link_.feed(data, n, [this](const std::uint8_t* p, std::size_t len) { handle_frame(p, len); });
}

std::size_t Firmware::take_link_bytes(std::uint8_t* out, std::size_t size) noexcept { return tx_.take(out, size); }

std::size_t Firmware::take_sender_answer(std::uint8_t* out, std::size_t size) noexcept {
  return keys_.take_sender_answer(out, size);
}

// One copy of the queue's framing for every sender (telemetry, replies, pages, timing): not
// inlined into each of them, which would cost the image about 400 bytes.
[[gnu::noinline]] void Firmware::send(const std::uint8_t* payload, std::size_t n) noexcept {
  if (!tx_.push(payload, n)) count(kTelemetryDropped);
}

void Firmware::reply(const protocol::Command& c, NackReason r) noexcept { reply(c.type, c.seq, r); }

void Firmware::reply(MsgType type, std::uint16_t seq, NackReason r) noexcept {
  protocol::Reply m{r == NackReason::none ? MsgType::ack : MsgType::nack, tx_seq_++, type, seq, r, keys_.session()};
  std::uint8_t payload[16];
  const std::size_t n = protocol::encode_reply(m, payload, sizeof payload);
  if (r != NackReason::none) count(kRejectedCommands);
  if (keys_.keep_for_sender(r, payload, n)) return;
  send(payload, n);
}

void Firmware::handle_frame(const std::uint8_t* p, std::size_t n) noexcept {
  protocol::Command c{};
  bool is_signed = false;
  const protocol::LinkDecode d = protocol::decode_link_command(p, n, c, is_signed);
  if (d != protocol::LinkDecode::ok) {
    reply(c, protocol::nack_for(d));  // what can be read of it
    return;
  }
  // The key itself: not signed (there is nothing to sign it with yet), only on a local line.
  if (c.type == MsgType::provision_key) {
    provision_from_link(c);
    return;
  }
  const NackReason auth = authenticate(p, n, is_signed);
  if (auth != NackReason::none) {
    reply(c, auth);
    return;
  }
  ++accepted_commands_;
  const NackReason r = execute_command(c);
  if (r != NackReason::pending) reply(c, r);  // a save is answered once it is written
}

NackReason Firmware::authenticate(const std::uint8_t* p, std::size_t n, bool is_signed) noexcept {
  if (keys_.insecure()) return NackReason::none;
  if (!is_signed) {
    count(kUnsignedCommands);
    return NackReason::unsigned_command;
  }
  switch (keys_.verify(p, n, tick_count())) {
    case protocol::AuthResult::ok: return NackReason::none;
    case protocol::AuthResult::no_key: count(kBadSignatures); return NackReason::no_key;
    case protocol::AuthResult::unknown_key: count(kBadSignatures); return NackReason::unknown_key;
    case protocol::AuthResult::bad_sender: count(kBadSignatures); return NackReason::bad_sender;
    case protocol::AuthResult::bad_signature: count(kBadSignatures); return NackReason::bad_signature;
    // A genuine command of an earlier boot (or of another platform with this key) is a replay.
    case protocol::AuthResult::other_session: count(kReplayedCommands); return NackReason::other_session;
    case protocol::AuthResult::replayed: count(kReplayedCommands); return NackReason::replayed;
    case protocol::AuthResult::stale: count(kStaleCommands); return NackReason::stale;
    case protocol::AuthResult::session_unsaved:
      // The boot's write failed (or is still under way): tried again, so that a store that
      // failed once does not need a reboot.
      if (!save_.pending() && keys_.session_fresh()) request_save(false, MsgType::param_save, 0);
      return NackReason::session_unsaved;
  }
  return NackReason::bad_signature;
}

void Firmware::provision_key(std::uint8_t key_id, const std::uint8_t (&key)[protocol::kKeySize],
                             std::uint64_t salt) noexcept {
  keys_.provision(key_id, key, salt);
  request_save(false, MsgType::provision_key, 0);
}

void Firmware::provision_from_link(const protocol::Command& c) noexcept {
  const NackReason r = !local_provisioning_ ? NackReason::not_local
                       : keys_.has_key()    ? NackReason::key_present
                                            : NackReason::none;
  if (r != NackReason::none) {
    reply(c, r);
    return;
  }
  // Taken: an accepted command, so a shell serving several peers answers this one.
  ++accepted_commands_;
  std::uint8_t key[protocol::kKeySize];
  for (std::size_t i = 0; i < protocol::kKeySize; ++i) key[i] = c.key[i];
  keys_.provision(c.key_id, key, c.salt);
  // Answered once the store holds it (a shell that cannot store it answers storage_failed;
  // the key then takes no command until a later save holds its session).
  request_save(true, c.type, c.seq);
  if (!save_.pending()) reply(c, NackReason::storage_failed);
}

void Firmware::start_reference(control::Scenario s, const model::Vec6& hold_pose, bool user) noexcept {
  offboard_.end();  // a reference of the platform's own: its controller has the legs again
  generator_.start(s, user ? frames_.to_user(hold_pose) : hold_pose);
  user_reference_ = user;
  scenario_ = scenario_id(s);
  controllers_.restart(estimators_.state());
  reference_start_tick_ = tick_count();
}

NackReason Firmware::execute_command(const protocol::Command& c) noexcept {
  const Mode m = mode();
  const Mode stored = static_cast<Mode>(mode_.load(std::memory_order_acquire));
  const bool running = m == Mode::run;
  // The link-loss stop runs to its end: nothing but disarm (and the harmless) meanwhile.
  if (link_watch_.stopping() &&
      (c.type == MsgType::hold || c.type == MsgType::goto_pose || c.type == MsgType::stream_point ||
       c.type == MsgType::run_scenario || c.type == MsgType::offboard_legs || c.type == MsgType::offboard_pose)) {
    return NackReason::link_lost;
  }
  switch (c.type) {
    case MsgType::heartbeat: link_watch_.heartbeat(tick_count()); return NackReason::none;
    case MsgType::arm:
      if (m == Mode::fault) return NackReason::faulted;
      if (m != Mode::idle) return NackReason::wrong_mode;
      if (!controllers_.ready(controller_)) return NackReason::controller_not_ready;
      start_reference(control::Scenario::hold, estimators_.state().head<6>());
      offboard_.reset();
      link_watch_.arm(tick_count());
      mode_.store(static_cast<std::uint8_t>(Mode::run), std::memory_order_release);
      return NackReason::none;
    case MsgType::disarm:
      if (stored == Mode::run) mode_.store(static_cast<std::uint8_t>(Mode::idle), std::memory_order_release);
      if (cal_routine_.running()) {
        cal_routine_.abort(CalReason::disarm);
        end_calibration();
        return NackReason::none;
      }
      link_watch_.disarm();
      return (stored == Mode::run || stored == Mode::idle) ? NackReason::none : NackReason::wrong_mode;
    case MsgType::calibrate: {
      if (m == Mode::fault) return NackReason::faulted;
      if (m != Mode::idle) return NackReason::wrong_mode;
      if ((c.calibrate_flags & ~protocol::kCalibrateSave) != 0U) return NackReason::bad_argument;
      // Drives off until the routine's first step, before the tick sees the mode.
      cal_duty_box_.post(CalDuty{});
      double home[fastloop::kChannels];
      home_stroke_fraction(home);
      cal_routine_.start(home);
      cal_save_ = (c.calibrate_flags & protocol::kCalibrateSave) != 0U;
      link_watch_.arm(tick_count());
      mode_.store(static_cast<std::uint8_t>(Mode::calibrate), std::memory_order_release);
      return NackReason::none;
    }
    case MsgType::hold:
      if (!running) return m == Mode::fault ? NackReason::faulted : NackReason::wrong_mode;
      start_reference(control::Scenario::hold, reference_.q);
      return NackReason::none;
    case MsgType::goto_pose: {
      if (!running) return m == Mode::fault ? NackReason::faulted : NackReason::wrong_mode;
      const model::Vec6 to = to_vec6(c.pose);
      const double duration_s = static_cast<double>(c.duration_ms) * 1e-3;
      // In the user's frames, from where the reference is: the line is theirs (a rotation
      // about the pivot), and the check judges the platform's poses along it.
      const model::Vec6 from = frames_.to_user(reference_.q);
      const NackReason r = check_goto(limits_, from, to, duration_s, &frames_);
      if (r != NackReason::none) return r;
      // The cubic at rest at both ends (the stream's Hermite between two points at rest):
      // its acceleration falls linearly from 6 delta / T^2 to minus that, which the two
      // points carry for the generator to interpolate, exactly, as the feed-forward.
      const model::Vec6 accel = 6.0 * (to - from) / (duration_s * duration_s);
      start_reference(control::Scenario::stream, reference_.q);
      generator_.push(control::Reference{0.0, from, model::Vec6::Zero(), accel});
      generator_.push(control::Reference{duration_s, to, model::Vec6::Zero(), -accel});
      return NackReason::none;
    }
    case MsgType::stream_point: {
      if (!running) return m == Mode::fault ? NackReason::faulted : NackReason::wrong_mode;
      const control::Reference point{static_cast<double>(c.t_ms) * 1e-3, to_vec6(c.pose), to_vec6(c.rate),
                                     to_vec6(c.accel)};
      const control::Reference platform = control::to_platform(frames_, point);
      const NackReason r = check_stream_point(limits_, platform.q, platform.qdot, platform.qddot);
      if (r != NackReason::none) return r;
      // A stream of the platform's own (the soft stop's) is not one a user's point extends.
      const bool fresh = generator_.scenario() != control::Scenario::stream || !user_reference_;
      if (!fresh && generator_.queued() >= control::ReferenceGenerator::kStreamCapacity) {
        return NackReason::queue_full;
      }
      if (fresh) start_reference(control::Scenario::stream, reference_.q);
      if (!generator_.push(point)) return NackReason::not_in_order;
      return NackReason::none;
    }
    case MsgType::offboard_legs:
    case MsgType::offboard_pose: {
      if (!running) return m == Mode::fault ? NackReason::faulted : NackReason::wrong_mode;
      const NackReason r = offboard_.take(c, tick_count(), offboard_limits(), actuator_map_, last_legs_m_);
      if (r == NackReason::none) scenario_ = protocol::ScenarioId::offboard;
      return r;
    }
    case MsgType::run_scenario: {
      if (!running) return m == Mode::fault ? NackReason::faulted : NackReason::wrong_mode;
      control::Scenario s;
      // A stream starts with its first point, not by name.
      if (!scenario_from_id(c.scenario, s) || s == control::Scenario::stream) return NackReason::bad_argument;
      start_reference(s, estimators_.state().head<6>());
      return NackReason::none;
    }
    case MsgType::select_controller:
      if (m != Mode::idle && m != Mode::init) return NackReason::wrong_mode;
      if (!control::is_controller(c.controller)) return NackReason::bad_argument;
      controller_ = static_cast<control::ControllerId>(c.controller);
      return NackReason::none;
    case MsgType::select_estimator:
      // Another estimator starts from its init, at rest: INIT again, as after a calibration.
      if (m != Mode::idle && m != Mode::init) return NackReason::wrong_mode;
      if (!estimation::is_estimator(c.estimator)) return NackReason::bad_argument;
      estimators_.select(static_cast<estimation::EstimatorId>(c.estimator), estimator_setup());
      mode_.store(static_cast<std::uint8_t>(Mode::init), std::memory_order_release);
      return NackReason::none;
    case MsgType::clear_fault: {
      const std::uint32_t f = faults();
      if (f == 0U) return NackReason::none;
      if ((f & kFaultPotOpenMask) != 0U && invalid_codes_now_.load(std::memory_order_acquire) != 0U) {
        return NackReason::fault_persists;
      }
      if ((f & fault_mask(kFaultLinkLoss)) != 0U &&
          link_watch_.age_ms(tick_count()) > static_cast<std::uint32_t>(params_.values().link_loss_timeout_ms)) {
        return NackReason::fault_persists;
      }
      if ((f & fault_mask(kFaultImuTimeout)) != 0U && tick_count() - last_imu_tick_.load(std::memory_order_acquire) >
                                                          static_cast<std::uint32_t>(kFast.imu_timeout_ticks)) {
        return NackReason::fault_persists;
      }
      // The supervisor leaves RUN before the faults go, so clearing never resumes driving.
      Mode next = Mode::idle;
      if ((f & (fault_mask(kFaultEkf) | fault_mask(kFaultFk) | fault_mask(kFaultImuNoisy))) != 0U ||
          !estimators_.initialised()) {
        estimators_.restart(estimator_setup());
        next = Mode::init;
      }
      mode_.store(static_cast<std::uint8_t>(next), std::memory_order_release);
      start_reference(control::Scenario::hold, estimators_.state().head<6>());
      clear_requested_.store(true, std::memory_order_release);
      return NackReason::none;
    }
    case MsgType::param_list:
    case MsgType::param_get:
    case MsgType::param_set:
    case MsgType::param_save:
    case MsgType::param_reset: return execute_param_command(c);
    // The board's own link has one program on it, which is always in control; a shared
    // session (stewartctl serve) answers these itself.
    case MsgType::take_control: return c.take_over <= 1U ? NackReason::none : NackReason::bad_argument;
    case MsgType::release_control: return NackReason::none;
    default: return NackReason::unknown_type;
  }
}

// ---- parameters -----------------------------------------------------------------------

void Firmware::adopt_param_values() noexcept {
  const params::RuntimeParams& v = params_.values();
  tuning_box_.post(fastloop::tuning_of(fastloop::make_fast_config(v.fast)));
  // Commands are judged against the same soft limits the fast loop holds the legs to.
  limits_ = make_command_limits(profile_, v.fast.soft_limit_margin_m);
  frames_.set(v.frames);
  estimators_.configure(estimator_setup());
  controllers_.configure(v.controllers);
}

estimation::EstimatorSetup Firmware::estimator_setup() const noexcept {
  const params::RuntimeParams& v = params_.values();
  return estimation::EstimatorSetup{profile_, v.estimation,
                                    fastloop::position_lag_s(fastloop::make_fast_config(v.fast), v.fast.tick_hz),
                                    v.estimators};
}

ImageLoad Firmware::load_params(const std::uint8_t* image, std::size_t n) noexcept {
  const ImageLoad load = params_.load(image, n, keys_.record_to_load());
  if (load == ImageLoad::ok) {
    // A new boot: its session is stored (the same values, the boot count raised) before it
    // takes a command, so that nothing signed in an earlier boot is obeyed in this one.
    if (keys_.resume_loaded()) request_save(false, MsgType::param_save, 0);
  } else {
    count(kParamLoadFailures);
  }
  adopt_param_values();
  return load;
}

void Firmware::no_params(ImageLoad why) noexcept {
  params_.load_defaults(why);
  keys_.forget();
  count(kParamLoadFailures);
  adopt_param_values();
}

const std::uint8_t* Firmware::save_request(std::size_t& n) const noexcept { return save_.image(n); }

void Firmware::request_save(bool answer, MsgType command, std::uint16_t command_seq) noexcept {
  save_.request(params_.store(), keys_.record_to_save(), params_.seq() + 1U, answer, command, command_seq);
}

void Firmware::save_done(bool ok) noexcept {
  const SaveRequest::Finished done = save_.finish();
  if (!done.was_pending) return;
  if (ok) {
    params_.saved(done.seq);
    // Every image holds the key record as it is now: this boot's count among it.
    keys_.saved();
  }
  if (cal_saving_ && !ok) cal_routine_.mark(CalReason::storage_failed);
  cal_saving_ = false;
  if (done.answer) reply(done.command, done.command_seq, ok ? NackReason::none : NackReason::storage_failed);
}

void Firmware::send_param_value(const protocol::Command& c, const params::ParamInfo& row) noexcept {
  std::uint8_t payload[protocol::kParamValueSize];
  send(payload, params_.encode_value(c, row, tx_seq_++, payload, sizeof payload));
}

void Firmware::send_param_page(const protocol::Command& c) noexcept {
  std::uint8_t payload[protocol::kParamPageSize];
  send(payload, params_.encode_page(c, tx_seq_++, payload, sizeof payload));
}

NackReason Firmware::execute_param_command(const protocol::Command& c) noexcept {
  switch (c.type) {
    case MsgType::param_list: {
      const NackReason r = ParamService::check_list(c);
      if (r != NackReason::none) return r;
      send_param_page(c);
      return NackReason::none;
    }
    case MsgType::param_get: {
      const params::ParamInfo* row = params::find_param(c.param_id);
      if (row == nullptr) return NackReason::unknown_param;
      send_param_value(c, *row);
      return NackReason::none;
    }
    case MsgType::param_set: {
      const NackReason r = params_.set(c.param_id, c.param_value, mode_bit());
      if (r != NackReason::none) return r;
      adopt_param_values();
      send_param_value(c, *params::find_param(c.param_id));
      return NackReason::none;
    }
    case MsgType::param_reset: {
      const NackReason r = params_.reset(c.param_id, mode_bit());
      if (r != NackReason::none) return r;
      adopt_param_values();
      return NackReason::none;
    }
    case MsgType::param_save:
      if (save_.pending()) return NackReason::busy;
      request_save(true, c.type, c.seq);
      return save_.pending() ? NackReason::pending : NackReason::storage_failed;
    default: return NackReason::unknown_type;
  }
}

}  // namespace stewart::runtime
