#include "runtime/calibration_routine.hpp"

#include <cmath>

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
    case CalPhase::homing: return "homing";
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

void CalibrationRoutine::start(const double (&home_fraction)[kCalLegs]) noexcept {
  reason_ = CalReason::none;
  steps_ = 0;
  for (int i = 0; i < kCalLegs; ++i) {
    result_[i] = CalLegResult::pending;
    retracted_[i] = 0;
    extended_[i] = 0;
    const double h = home_fraction[i];
    home_fraction_[i] = h > 0.0 ? (h < 1.0 ? h : 1.0) : 0.0;  // NaN too: to the retracted end
    leg_[i] = Leg{};
  }
  begin_phase(CalPhase::retracting);
}

// The filter and the targets carry over from one phase to the next: the legs are held
// where the last phase left them.
void CalibrationRoutine::begin_phase(CalPhase p) noexcept {
  phase_ = p;
  phase_steps_ = 0;
  moving_steps_ = 0;
  stopped_ = 0;
  for (Leg& l : leg_) {
    l.window_sum = 0;
    l.prev_window_sum = 0;
    l.window_n = 0;
    l.still = 0;
    l.has_prev = false;
    l.measuring = false;
    l.done = false;
    l.measure_sum = 0;
    l.measure_n = 0;
    l.measure_steps = 0;
  }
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

void CalibrationRoutine::filter(int i, std::uint16_t raw) noexcept {
  Leg& l = leg_[i];
  if (!valid(raw)) return;  // a bad sample is left out (the fast loop judges pots)
  std::uint16_t code = raw;
  if (l.recent_n < 2) {
    l.recent[l.recent_n++] = raw;
  } else {
    code = median3(l.recent[0], l.recent[1], raw);
    l.recent[0] = l.recent[1];
    l.recent[1] = raw;
  }
  l.code = code;
  if (!l.has_code) l.target = code;  // held where it is until the targets move
  l.has_code = true;
}

void CalibrationRoutine::watch_stop(int i) noexcept {
  Leg& l = leg_[i];
  if (l.done || !l.has_code) return;
  const auto code = static_cast<std::int32_t>(l.code);
  if (l.measuring) {
    // Still pushing against the stop: a sample far from where it stopped is a spike.
    const std::int32_t at = l.prev_window_sum / p_.window_steps;
    ++l.measure_steps;
    if (abs32(code - at) <= 4 * p_.still_codes) {
      l.measure_sum += code;
      ++l.measure_n;
    }
    if (l.measure_steps < p_.measure_steps) return;
    l.done = true;
    stopped_ = static_cast<std::uint8_t>(stopped_ | (1U << i));
    // Most samples spikes: no trustworthy code, which the judgement reports as no stop.
    if (l.measure_n < p_.measure_steps / 2) {
      l.target = l.code;
      return;
    }
    const std::uint16_t c = rounded_mean(l.measure_sum, l.measure_n);
    const bool inwards = phase_ == CalPhase::retracting;
    (inwards ? retracted_ : extended_)[i] = c;
    l.target = static_cast<double>(c) + (inwards ? p_.back_off_codes : -p_.back_off_codes);
    return;
  }
  // Stillness only once the leg had time to get going (a leg that drives the wrong way keeps
  // the targets waiting from the start: it has to be seen at its stop all the same).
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
  // Standing still close to its target is a leg waiting for the others; far behind it, a
  // leg pushing against something.
  const bool pushing = std::fabs(l.target - l.code) >= p_.push_codes;
  if (l.still >= p_.still_windows && pushing) l.measuring = true;
}

double CalibrationRoutine::speed() const noexcept {
  const auto ramp = static_cast<std::uint32_t>(p_.ramp_steps);
  const double f = ramp > 0U && moving_steps_ < ramp ? static_cast<double>(moving_steps_) / ramp : 1.0;
  return p_.speed_codes_per_step * f;
}

bool CalibrationRoutine::lagging() const noexcept {
  for (const Leg& l : leg_) {
    if (!l.done && l.has_code && std::fabs(l.target - l.code) > p_.lag_codes) return true;
  }
  return false;
}

void CalibrationRoutine::advance(int sign) noexcept {
  if (lagging()) return;
  ++moving_steps_;
  const double v = sign * speed();
  for (Leg& l : leg_) {
    if (l.done || !l.has_code) continue;
    // Bounded just beyond the valid band: a stop near its edge must still see its leg push
    // (push_codes behind), while a target further out could only be a runaway.
    const double room = 2.0 * p_.lag_codes;
    l.target = std::fmin(open_high_ + room, std::fmax(open_low_ - room, l.target + v));
  }
}

void CalibrationRoutine::drive(CalDuty& out) const noexcept {
  for (int i = 0; i < kCalLegs; ++i) {
    const Leg& l = leg_[i];
    if (!l.has_code) continue;
    const double d = std::fmin(p_.duty, std::fmax(-p_.duty, p_.gain_duty_per_code * (l.target - l.code)));
    out.duty_q15[i] = static_cast<std::int16_t>(d * 32767.0);
  }
}

void CalibrationRoutine::step(const std::uint16_t (&code)[kCalLegs], CalDuty& out) noexcept {
  for (std::int16_t& d : out.duty_q15) d = 0;
  if (!running()) return;
  ++steps_;
  ++phase_steps_;
  for (int i = 0; i < kCalLegs; ++i) filter(i, code[i]);
  switch (phase_) {
    case CalPhase::reversing:
      if (phase_steps_ >= static_cast<std::uint32_t>(p_.rest_steps)) begin_phase(CalPhase::extending);
      break;
    case CalPhase::homing: step_homing(); break;
    default: {
      for (int i = 0; i < kCalLegs; ++i) watch_stop(i);
      const bool all = stopped_ == (1U << kCalLegs) - 1U;
      if (all || phase_steps_ >= static_cast<std::uint32_t>(p_.phase_timeout_steps)) {
        if (phase_ == CalPhase::retracting) {
          begin_phase(CalPhase::reversing);
        } else {
          judge();
        }
        break;
      }
      advance(phase_ == CalPhase::retracting ? -1 : 1);
      break;
    }
  }
  if (running()) drive(out);
}

// From where the extension left each leg to its home code, along a straight line in code
// that every leg finishes at once (the largest travel at the target speed).
void CalibrationRoutine::begin_homing() noexcept {
  begin_phase(CalPhase::homing);
  homing_s_ = 0.0;
  for (Leg& l : leg_) l.from = l.target;
}

void CalibrationRoutine::step_homing() noexcept {
  const auto rest = static_cast<std::uint32_t>(p_.rest_steps);
  if (phase_steps_ <= rest) return;
  double home[kCalLegs];
  double travel = 0.0;
  for (int i = 0; i < kCalLegs; ++i) {
    home[i] = retracted_[i] + home_fraction_[i] * (extended_[i] - retracted_[i]);
    travel = std::fmax(travel, std::fabs(home[i] - leg_[i].from));
  }
  if (homing_s_ < 1.0 && !lagging()) {
    ++moving_steps_;
    homing_s_ = travel > speed() ? std::fmin(1.0, homing_s_ + speed() / travel) : 1.0;
  }
  stopped_ = 0;
  for (int i = 0; i < kCalLegs; ++i) {
    Leg& l = leg_[i];
    l.target = l.from + (home[i] - l.from) * homing_s_;
    if (l.has_code && std::fabs(l.code - home[i]) <= p_.home_tolerance_codes) {
      stopped_ = static_cast<std::uint8_t>(stopped_ | (1U << i));
    }
  }
  // A leg that does not get there in time is left where it is: the calibration itself
  // has passed.
  const bool home_reached = homing_s_ >= 1.0 && stopped_ == (1U << kCalLegs) - 1U;
  if (home_reached || phase_steps_ >= rest + static_cast<std::uint32_t>(p_.phase_timeout_steps)) {
    phase_ = CalPhase::passed;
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
    begin_homing();
    return;
  }
  phase_ = CalPhase::failed;
  reason_ = CalReason::legs;
}

}  // namespace stewart::runtime
