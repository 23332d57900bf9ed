// params::kFastLoop in the fast loop's fixed-point formats, converted at compile time.
// Every conversion rounds to nearest (the types' modes) and saturates; a parameter outside
// what its format can hold is a compile error below, not a silently clamped gain.
#pragma once

#include <cstdint>

#include "fastloop/signals.hpp"
#include "params/fastloop.hpp"

namespace stewart::fastloop {

inline constexpr int kChannels = params::kFastChannels;
// The interpolation spans one slow period; its weight table is sized for it.
inline constexpr int kInterpolationTicks = params::kFastLoop.ticks_per_slow_step;

struct Calibration {
  AdcCode offset[kChannels];  // code at the retracted end
  CalGain gain[kChannels];    // stroke per code
};

struct FastConfig {
  Calibration cal;
  AdcCode open_low;  // code <= open_low or >= open_high: invalid this tick
  AdcCode open_high;
  std::uint8_t open_pot_ticks;
  FilterCoef position_alpha;
  FilterCoef velocity_alpha;
  TickRate tick_rate;
  Kp kp;
  Ki ki;
  Kv kv;
  Duty duty_limit;
  Duty duty_slew;  // per tick
  Position hold_enter;
  Position hold_leave;
  Position soft_min;
  Position soft_max;
  Position tracking_limit;
  Duty stall_duty;
  Position stall_travel;
  std::uint16_t tracking_ticks;
  std::uint16_t stale_ticks;
  // weight[k] = (kInterpolationTicks - k) / kInterpolationTicks: weight[0] = 1 and
  // weight[kInterpolationTicks] = 0 exactly, so the reference starts at the previous target
  // and ends on the posted one bit for bit.
  Weight weight[kInterpolationTicks + 1];
};

namespace detail {

// exp(-x) for 0 <= x <= 4 by its Taylor series in constexpr double (a compile-time helper;
// nothing here runs on the target). 40 terms: the remainder is below 1e-20.
constexpr double exp_neg(double x) {
  double term = 1.0;
  double sum = 1.0;
  for (int n = 1; n < 40; ++n) {
    term *= -x / n;
    sum += term;
  }
  return sum;
}

constexpr double kTwoPi = 6.283185307179586;

constexpr FilterCoef filter_coefficient(double cutoff_hz, int tick_hz) {
  return fx::from_double<FilterCoef>(1.0 - exp_neg(kTwoPi * cutoff_hz / tick_hz));
}

template <class T>
constexpr bool representable(double v) {
  return v >= T::lowest().to_double() && v <= T::highest().to_double();
}

}  // namespace detail

constexpr FastConfig make_fast_config(const params::FastLoop& p) {
  FastConfig c{};
  for (int i = 0; i < kChannels; ++i) {
    c.cal.offset[i] = fx::from_int<AdcCode>(p.adc_code_retracted[i]);
    c.cal.gain[i] = fx::from_double<CalGain>(p.stroke_m / (p.adc_code_extended[i] - p.adc_code_retracted[i]));
  }
  c.open_low = fx::from_int<AdcCode>(p.adc_open_low_code);
  c.open_high = fx::from_int<AdcCode>(p.adc_open_high_code);
  c.open_pot_ticks = static_cast<std::uint8_t>(p.open_pot_ticks);
  c.position_alpha = detail::filter_coefficient(p.position_filter_hz, p.tick_hz);
  c.velocity_alpha = detail::filter_coefficient(p.velocity_filter_hz, p.tick_hz);
  c.tick_rate = fx::from_int<TickRate>(p.tick_hz);
  c.kp = fx::from_double<Kp>(p.kp_duty_per_m);
  c.ki = fx::from_double<Ki>(p.ki_duty_per_m_s / p.tick_hz);
  c.kv = fx::from_double<Kv>(p.kv_duty_per_m_s);
  c.duty_limit = fx::from_double<Duty>(p.duty_limit);
  c.duty_slew = fx::from_double<Duty>(p.duty_slew_per_s / p.tick_hz);
  c.hold_enter = fx::from_double<Position>(p.hold_enter_m);
  c.hold_leave = fx::from_double<Position>(p.hold_leave_m);
  c.soft_min = fx::from_double<Position>(p.soft_limit_margin_m);
  c.soft_max = fx::from_double<Position>(p.stroke_m - p.soft_limit_margin_m);
  c.tracking_limit = fx::from_double<Position>(p.tracking_error_limit_m);
  c.stall_duty = fx::from_double<Duty>(p.stall_duty);
  c.stall_travel = fx::from_double<Position>(p.stall_travel_m);
  c.tracking_ticks = static_cast<std::uint16_t>(p.tracking_error_ticks);
  c.stale_ticks = static_cast<std::uint16_t>(p.stale_setpoint_ticks);
  for (int k = 0; k <= kInterpolationTicks; ++k) {
    c.weight[k] = fx::from_double<Weight>(static_cast<double>(kInterpolationTicks - k) / kInterpolationTicks);
  }
  return c;
}

// How far the filtered position trails a leg moving at a constant rate: (1 - a) / a ticks
// for the first-order filter p += a (s - p) (its steady-state lag on a ramp).
constexpr double position_lag_s(const FastConfig& c, int tick_hz) {
  const double a = c.position_alpha.to_double();
  return a > 0.0 ? (1.0 - a) / a / tick_hz : 0.0;
}

// The parameters must fit their formats (a saturated gain would be a different controller).
constexpr bool fits(const params::FastLoop& p) {
  bool ok = p.tick_hz > 0 && p.tick_hz <= TickRate::highest().to_double() &&
            p.ticks_per_slow_step == kInterpolationTicks && p.open_pot_ticks > 0 && p.open_pot_ticks < 256 &&
            p.tracking_error_ticks > 0 && p.tracking_error_ticks < 65536 && p.stale_setpoint_ticks > 0 &&
            p.stale_setpoint_ticks < 65536 && p.adc_open_low_code >= 0 && p.adc_open_low_code < p.adc_open_high_code &&
            p.adc_open_high_code <= p.adc_max_code && p.adc_max_code <= AdcCode::highest().to_double();
  for (int i = 0; i < kChannels; ++i) {
    ok = ok && p.adc_code_retracted[i] > p.adc_open_low_code && p.adc_code_extended[i] < p.adc_open_high_code &&
         p.adc_code_retracted[i] < p.adc_code_extended[i] &&
         detail::representable<CalGain>(p.stroke_m / (p.adc_code_extended[i] - p.adc_code_retracted[i]));
  }
  return ok && detail::representable<Kp>(p.kp_duty_per_m) && detail::representable<Ki>(p.ki_duty_per_m_s / p.tick_hz) &&
         detail::representable<Kv>(p.kv_duty_per_m_s) && p.duty_limit > 0.0 && p.duty_limit < 1.0 &&
         p.duty_slew_per_s > 0.0 && p.stroke_m > 2.0 * p.soft_limit_margin_m && p.stroke_m < 1.0 &&
         p.hold_enter_m >= 0.0 && p.hold_leave_m >= p.hold_enter_m && p.hold_leave_m < p.tracking_error_limit_m &&
         p.soft_limit_margin_m >= 0.0 && p.tracking_error_limit_m > 0.0 && p.stall_duty > 0.0 &&
         p.stall_duty <= p.duty_limit && p.stall_travel_m > 0.0;
}
static_assert(fits(params::kFastLoop), "params::kFastLoop does not fit the fast loop's formats");
// A slow loop that stops must be reported as an overrun, not as its symptom.
static_assert(params::kFastLoop.stale_setpoint_ticks >
                  (params::kFastLoop.slow_overruns_to_fault + 1) * params::kFastLoop.ticks_per_slow_step,
              "the stale-setpoint watchdog must fire after the overrun fault");

inline constexpr FastConfig kFastConfig = make_fast_config(params::kFastLoop);

// The part of a FastConfig an operator tunes at run time (the parameter table's live rows):
// everything but the converter's open-pot thresholds, the drive's duty limit and slew, the
// tick rate, the stale-setpoint time and the interpolation, which are properties of the
// hardware and of the loop's structure, and kv, which is off by design (params/fastloop.hpp)
// and whose test costs more than the tick's budget has room for (fast_step_built_in).
struct Tuning {
  Calibration cal;
  FilterCoef position_alpha;
  FilterCoef velocity_alpha;
  Kp kp;
  Ki ki;
  Position hold_enter;
  Position hold_leave;
  Position soft_min;
  Position soft_max;
  Position tracking_limit;
  // -tracking_limit, formed once (derive_negatives) rather than in every tick: a position
  // error e is far when e > tracking_limit or e < tracking_limit_neg, which is
  // |e| > tracking_limit with |e| saturated (at the largest limit the lowest error is not
  // far either).
  Position tracking_limit_neg;
  Duty stall_duty;
  Duty stall_duty_neg;  // -stall_duty, likewise
  Position stall_travel;
  Position stall_travel_neg;  // -stall_travel, likewise
  std::uint16_t tracking_ticks;
};

// The fields the fast step forms from others, the negatives of the tracking limit and the
// stall travel, set from them (after a change to either). The fabric's fast loop has no
// registers for them: it forms the magnitudes instead.
constexpr void derive_negatives(Tuning& t) {
  t.tracking_limit_neg =
      t.tracking_limit == Position::highest() ? Position::lowest() : fx::convert<Position>(-t.tracking_limit);
  t.stall_travel_neg = fx::convert<Position>(-t.stall_travel);
}

constexpr Tuning tuning_of(const FastConfig& c) {
  Tuning t{c.cal,
           c.position_alpha,
           c.velocity_alpha,
           c.kp,
           c.ki,
           c.hold_enter,
           c.hold_leave,
           c.soft_min,
           c.soft_max,
           c.tracking_limit,
           Position{},
           c.stall_duty,
           fx::convert<Duty>(-c.stall_duty),
           c.stall_travel,
           Position{},
           c.tracking_ticks};
  derive_negatives(t);
  return t;
}

}  // namespace stewart::fastloop
