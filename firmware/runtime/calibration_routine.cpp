#include "runtime/calibration_routine.hpp"

namespace stewart::runtime {
namespace {

std::int32_t abs32(std::int32_t x) noexcept { return x < 0 ? -x : x; }

// The mean of `sum` over `n` samples, rounded to the nearest code (n > 0, sum >= 0).
std::uint16_t rounded_mean(std::int32_t sum, std::uint16_t n) noexcept {
  return static_cast<std::uint16_t>((sum + n / 2) / n);
}

std::uint16_t median3(std::uint16_t a, std::uint16_t b, std::uint16_t c) noexcept {
  const std::uint16_t lo = a < b ? a : b;
  const std::uint16_t hi = a < b ? b : a;
  return c < lo ? lo : (c > hi ? hi : c);
}

}  // namespace

const char* to_string(CalPhase p) noexcept {
  switch (p) {
    case CalPhase::none: return "none";
    case CalPhase::retracting: return "retracting";
    case CalPhase::reversing: return "reversing";
    case CalPhase::extending: return "extending";
    case CalPhase::centring: return "centring";
    case CalPhase::passed: return "passed";
    case CalPhase::failed: return "failed";
    case CalPhase::aborted: return "aborted";
  }
  return "unknown";
}

const char* to_string(CalReason r) noexcept {
  switch (r) {
    case CalReason::none: return "none";
    case CalReason::legs: return "legs";
    case CalReason::fault: return "fault";
    case CalReason::disarm: return "disarm";
    case CalReason::link_lost: return "link_lost";
    case CalReason::inconsistent: return "inconsistent";
    case CalReason::storage_failed: return "storage_failed";
  }
  return "unknown";
}

const char* to_string(CalLegResult r) noexcept {
  switch (r) {
    case CalLegResult::pending: return "pending";
    case CalLegResult::ok: return "ok";
    case CalLegResult::no_stop: return "no_stop";
    case CalLegResult::no_travel: return "no_travel";
    case CalLegResult::reversed: return "reversed";
    case CalLegResult::span: return "span";
  }
  return "unknown";
}

CalibrationRoutine::CalibrationRoutine(const params::CalibrationParams& p, const params::FastLoop& f) noexcept
    : p_(p), open_low_(f.adc_open_low_code), open_high_(f.adc_open_high_code) {}

void CalibrationRoutine::start() noexcept {
  reason_ = CalReason::none;
  steps_ = 0;
  for (int i = 0; i < kCalLegs; ++i) {
    result_[i] = CalLegResult::pending;
    retracted_[i] = 0;
    extended_[i] = 0;
  }
  begin_phase(CalPhase::retracting);
}

void CalibrationRoutine::begin_phase(CalPhase p) noexcept {
  phase_ = p;
  phase_steps_ = 0;
  stopped_ = 0;
  for (Leg& l : leg_) l = Leg{};
}

void CalibrationRoutine::abort(CalReason why) noexcept {
  if (!running()) return;
  phase_ = CalPhase::aborted;
  reason_ = why;
}

void CalibrationRoutine::mark(CalReason why) noexcept {
  if (phase_ != CalPhase::passed) return;
  reason_ = why;
  if (why == CalReason::inconsistent) phase_ = CalPhase::failed;
}

void CalibrationRoutine::step_leg(int i, std::uint16_t raw) noexcept {
  Leg& l = leg_[i];
  if (l.done || !valid(raw)) return;  // a bad sample is left out (the fast loop judges pots)
  if (l.recent_n < 2) {
    l.recent[l.recent_n++] = raw;
    return;
  }
  const std::uint16_t code = median3(l.recent[0], l.recent[1], raw);
  l.recent[0] = l.recent[1];
  l.recent[1] = raw;
  if (l.measuring) {
    // Still pushing against the stop: a sample far from where it stopped is a spike.
    const std::int32_t at = l.prev_window_sum / p_.window_steps;
    ++l.measure_steps;
    if (abs32(static_cast<std::int32_t>(code) - at) <= 4 * p_.still_codes) {
      l.measure_sum += code;
      ++l.measure_n;
    }
    if (l.measure_steps < p_.measure_steps) return;
    l.done = true;
    stopped_ = static_cast<std::uint8_t>(stopped_ | (1U << i));
    // Most samples spikes: no trustworthy code, which the judgement reports as no stop.
    if (l.measure_n < p_.measure_steps / 2) return;
    const std::uint16_t c = rounded_mean(l.measure_sum, l.measure_n);
    (phase_ == CalPhase::retracting ? retracted_ : extended_)[i] = c;
    return;
  }
  // Stall detection only once the drive is at its duty.
  if (phase_steps_ <= static_cast<std::uint32_t>(p_.ramp_steps)) return;
  l.window_sum += code;
  if (++l.window_n < p_.window_steps) return;
  if (l.has_prev) {
    const bool still = abs32(l.window_sum - l.prev_window_sum) < p_.still_codes * p_.window_steps;
    l.still = still ? static_cast<std::uint16_t>(l.still + 1U) : std::uint16_t{0};
  }
  l.prev_window_sum = l.window_sum;
  l.has_prev = true;
  l.window_sum = 0;
  l.window_n = 0;
  if (l.still >= p_.still_windows) l.measuring = true;
}

// Ramped up over ramp_steps from the start of the drive, then held.
std::int16_t CalibrationRoutine::ramped_duty(std::uint32_t drive_steps) const noexcept {
  const double full = p_.duty * 32768.0;
  const double ramp = p_.ramp_steps > 0 && drive_steps < static_cast<std::uint32_t>(p_.ramp_steps)
                          ? static_cast<double>(drive_steps) / p_.ramp_steps
                          : 1.0;
  return static_cast<std::int16_t>(full * ramp);
}

void CalibrationRoutine::step(const std::uint16_t (&code)[kCalLegs], CalDuty& out) noexcept {
  for (std::int16_t& d : out.duty_q15) d = 0;
  if (!running()) return;
  ++steps_;
  ++phase_steps_;
  if (phase_ == CalPhase::reversing) {
    if (phase_steps_ >= static_cast<std::uint32_t>(p_.rest_steps)) begin_phase(CalPhase::extending);
    return;
  }
  if (phase_ == CalPhase::centring) {
    step_centring(code, out);
    return;
  }
  for (int i = 0; i < kCalLegs; ++i) step_leg(i, code[i]);
  if (stopped_ == (1U << kCalLegs) - 1U || phase_steps_ >= static_cast<std::uint32_t>(p_.phase_timeout_steps)) {
    if (phase_ == CalPhase::retracting) {
      begin_phase(CalPhase::reversing);
    } else {
      judge();
    }
    return;
  }
  const std::int16_t magnitude = ramped_duty(phase_steps_);
  const std::int16_t duty = phase_ == CalPhase::retracting ? static_cast<std::int16_t>(-magnitude) : magnitude;
  for (int i = 0; i < kCalLegs; ++i) {
    if (!leg_[i].done) out.duty_q15[i] = duty;
  }
}

// A rest, then each leg inwards until its code reaches the middle of its span. A leg that
// does not get there in time is left where it is: the calibration itself has passed.
void CalibrationRoutine::step_centring(const std::uint16_t (&code)[kCalLegs], CalDuty& out) noexcept {
  const auto rest = static_cast<std::uint32_t>(p_.rest_steps);
  if (phase_steps_ <= rest) return;
  for (int i = 0; i < kCalLegs; ++i) {
    const int middle = (retracted_[i] + extended_[i]) / 2;
    if (valid(code[i]) && code[i] <= middle) {
      leg_[i].done = true;
      stopped_ = static_cast<std::uint8_t>(stopped_ | (1U << i));
    }
  }
  if (stopped_ == (1U << kCalLegs) - 1U || phase_steps_ >= rest + static_cast<std::uint32_t>(p_.phase_timeout_steps)) {
    phase_ = CalPhase::passed;
    return;
  }
  const auto duty = static_cast<std::int16_t>(-ramped_duty(phase_steps_ - rest));
  for (int i = 0; i < kCalLegs; ++i) {
    if (!leg_[i].done) out.duty_q15[i] = duty;
  }
}

void CalibrationRoutine::judge() noexcept {
  bool all_ok = true;
  for (int i = 0; i < kCalLegs; ++i) {
    const int r = retracted_[i];
    const int e = extended_[i];
    CalLegResult res = CalLegResult::ok;
    if (r == 0 || e == 0) {
      res = CalLegResult::no_stop;
    } else if (e - r <= -p_.span_min_codes / 2) {
      res = CalLegResult::reversed;
    } else if (e - r < p_.span_min_codes / 2) {
      res = CalLegResult::no_travel;
    } else if (e - r < p_.span_min_codes || e - r > p_.span_max_codes) {
      res = CalLegResult::span;
    }
    result_[i] = res;
    all_ok = all_ok && res == CalLegResult::ok;
  }
  if (all_ok) {
    begin_phase(CalPhase::centring);
    return;
  }
  phase_ = CalPhase::failed;
  reason_ = CalReason::legs;
}

}  // namespace stewart::runtime
