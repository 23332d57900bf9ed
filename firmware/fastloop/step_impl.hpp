// The body of the fast loop's step (fast_loop.hpp), for the two translation units that
// instantiate it: fast_loop.cpp with a configuration read at run time, and
// fast_loop_built_in.cpp with kFastConfig's fixed part (the converter's thresholds, the
// drive's duty limit and slew, kv, the loop's structure) folded into the code as constants
// and its tunable part (Tuning: calibration, kp, ki, filters, thresholds, soft limits) read
// at run time. One body, so both give the same result; each unit holds one
// copy, so the compiler inlines the stages into it the same way. Not for other includers.
#pragma once

#include <cstdint>

#include "fastloop/fast_loop.hpp"

namespace stewart::fastloop::step_impl {
// Internal linkage on purpose: each of the two units keeps its own copy, specialised for its
// configuration, instead of the linker merging them into one.
namespace {

inline constexpr std::uint8_t bit(int i) noexcept { return static_cast<std::uint8_t>(1U << i); }

template <class T>
constexpr T saturating_increment(T n) noexcept {
  return n == static_cast<T>(~T{0}) ? n : static_cast<T>(n + 1U);
}

constexpr Position abs_position(Position x) noexcept { return x.raw() < 0 ? fx::convert<Position>(-x) : x; }

// The window a push stays in while its leg has not moved stall_travel: a position p has moved
// when p >= above or p <= below, which is |p - origin| >= stall_travel with the difference
// saturated (two Positions' difference fits 32 bits, and saturating it to 28 cannot take it
// below the travel), in two comparisons per tick instead of a difference and a magnitude.
inline void set_stall_window(ChannelState& ch, const Tuning& t) noexcept {
  ch.stall_above_raw = static_cast<std::int32_t>(ch.stall_origin.raw() + t.stall_travel.raw());
  ch.stall_below_raw = static_cast<std::int32_t>(ch.stall_origin.raw() + t.stall_travel_neg.raw());
}

// Stages 1-3: the code, the calibrated stroke, the filters. An invalid code leaves the
// filters holding their last values.
inline void sample(const FastConfig& __restrict c, const Tuning& t, ChannelState& __restrict ch, int i,
                   std::uint16_t code, FastOutputs& __restrict out, std::uint8_t& __restrict open_pot) noexcept {
  if (!code_valid(c, code)) {
    ch.invalid_ticks = saturating_increment(ch.invalid_ticks);
    out.invalid_code |= bit(i);
    if (ch.invalid_ticks >= c.open_pot_ticks) open_pot |= bit(i);
    return;
  }
  ch.invalid_ticks = 0;
  const Position stroke = calibrate(code, t.cal.offset[i], t.cal.gain[i]);
  if (!ch.primed) {
    ch.position = stroke;
    ch.position_prev = stroke;
    ch.velocity = Velocity{};
    ch.reference = stroke;
    ch.primed = true;
    return;
  }
  ch.position_prev = ch.position;
  ch.position = low_pass(ch.position, stroke, t.position_alpha);
  ch.velocity = low_pass(ch.velocity, differentiate(ch.position, ch.position_prev, c.tick_rate), t.velocity_alpha);
}

// Not tracking: no drive, and everything the controller remembers follows the leg, so that
// tracking starts without a bump from wherever the leg is.
inline void follow_leg(ChannelState& ch) noexcept {
  ch.reference = ch.position;
  ch.ref_from = ch.position;
  ch.ref_to = ch.position;
  ch.interp_tick = static_cast<std::uint8_t>(kInterpolationTicks);
  ch.rate = Velocity{};
  ch.duty_ff = Duty{};
  ch.duty = Duty{};
  ch.pi.integ = Integ{};
  ch.tracking_ticks = 0;
  ch.stall_ticks = 0;
  ch.holding = false;
}

// The PI's gains and fixed output range: the same for every channel and tick.
inline Pi::gains pi_gains(const FastConfig& c, const Tuning& t) noexcept {
  return Pi::gains{t.kp, t.ki, Ki{}, fx::convert<Duty>(-c.duty_limit), c.duty_limit};
}

// Stage 5 for one channel, on this tick's error (soft-banded reference - position):
// returns the duty, and reports which limits acted. A holding channel (ch.holding, decided
// by the caller) gets zero duty, its integrator frozen, instead of running the PI.
inline Duty control(const FastConfig& __restrict c, const Tuning& t, const Pi::gains& g, ChannelState& __restrict ch,
                    Position error, bool& saturated, bool& soft_limited) noexcept {
  // kv is 0 in the default parameters (the slow loop's duty carries the leg rate). The term
  // is then exactly duty_ff, which the compiler cannot see through the rounding of the sum.
  // kv stays compiled in (c, not t): read at run time, its test in every channel costs the
  // Zynq tick 40 instructions more than the budget has room for (make pil: 2,010).
  const Duty ff = c.kv.raw() == 0 ? ch.duty_ff : fx::convert<Duty>(ch.duty_ff + c.kv * (ch.rate - ch.velocity));
  Duty hi = fx::convert<Duty>(ch.duty + c.duty_slew);
  Duty lo = fx::convert<Duty>(ch.duty - c.duty_slew);
  if (hi > c.duty_limit) hi = c.duty_limit;
  if (lo < g.out_min) lo = g.out_min;
  if (hi < lo) hi = lo;  // only if duty_limit shrank below the last duty; slew wins
  // A stroke end beats the slew limit: pushing outwards stops in this tick.
  const bool at_max = ch.position >= t.soft_max;
  const bool at_min = ch.position <= t.soft_min;
  if (at_max && hi.raw() > 0) {
    hi = Duty{};
    if (lo > hi) lo = hi;
  }
  if (at_min && lo.raw() < 0) {
    lo = Duty{};
    if (hi < lo) hi = lo;
  }
  if (ch.holding) {
    // Held by the lead screw, which is self-locking (docs/hardware.md): the duty goes to zero
    // (through the same slew and limits as any duty) and the integrator is frozen for when
    // the leg moves again. Any duty here would turn the motor and creep the leg out of the
    // band; the proportional term would pass the position noise on, the integration wind.
    const Duty held = fx::clamp(Duty{}, lo, hi);
    ch.duty = held;
    return held;
  }
  const Pi::output u = Pi::step(g, ch.pi, error, ff, lo, hi);
  saturated = u.saturated_high || u.saturated_low;
  soft_limited = (at_max && u.saturated_high && hi.raw() == 0) || (at_min && u.saturated_low && lo.raw() == 0);
  ch.duty = u.u;
  return u.u;
}

// Stage 4's interpolation, the soft band and the error, and (Watch: while running) stage 6,
// the tracking and stall watchdogs, for every channel. One instance for each, rather than a
// test of the run flag in every channel (register-starved on the Cortex-A9, make pil).
template <bool Watch>
inline void advance(const FastConfig& __restrict c, const Tuning& t, FastState& __restrict s,
                    FastOutputs& __restrict out, std::int32_t (&__restrict error_raw)[kChannels]) noexcept {
  for (int i = 0; i < kChannels; ++i) {
    ChannelState& ch = s.ch[i];
    if (ch.interp_tick < kInterpolationTicks) ++ch.interp_tick;
    ch.reference = interpolate(ch.ref_from, ch.ref_to, c.weight[ch.interp_tick]);
    out.reference[i] = fx::clamp(ch.reference, t.soft_min, t.soft_max);
    const Position error = fx::convert<Position>(out.reference[i] - ch.position);
    error_raw[i] = static_cast<std::int32_t>(error.raw());
    // Stage 6: the tracking watchdog, on the reference the PI actually chases.
    if (Watch && ch.primed) {
      const bool far = error > t.tracking_limit || error < t.tracking_limit_neg;
      ch.tracking_ticks = far ? saturating_increment(ch.tracking_ticks) : std::uint16_t{0};
      // Stall: last tick's duty pushed hard towards the reference, and since the push
      // began the leg has not travelled stall_travel.
      const bool pushing =
          (ch.duty >= t.stall_duty && error.raw() > 0) || (ch.duty <= t.stall_duty_neg && error.raw() < 0);
      if (!pushing) {
        ch.stall_ticks = 0;
      } else if (ch.stall_ticks == 0 || ch.position.raw() >= ch.stall_above_raw ||
                 ch.position.raw() <= ch.stall_below_raw) {
        ch.stall_origin = ch.position;  // a push begins, or it moved: count again from here
        set_stall_window(ch, t);
        ch.stall_ticks = 1;
      } else {
        ch.stall_ticks = saturating_increment(ch.stall_ticks);
      }
      if (ch.tracking_ticks >= t.tracking_ticks || ch.stall_ticks > t.tracking_ticks) s.tracking |= bit(i);
    }
  }
}

// The whole step, for the configuration `c` with its tunable part `t`, on the ADC codes
// `code` (in.adc_code, or the shell's own array: the firmware's tick saves the copy).
inline void step(const FastConfig& __restrict c, const Tuning& t, FastState& __restrict s,
                 const std::uint16_t (&__restrict code)[kChannels], const FastInputs& __restrict in,
                 FastOutputs& __restrict out) noexcept {
  // Every per-channel field is written below; only the bit sets accumulate.
  out.invalid_code = 0U;
  out.saturated = 0U;
  out.soft_limited = 0U;
  out.holding = 0U;
  out.primed = 0U;
  // The sampling, adopting and control loops are unrolled, so that each channel's
  // constants (calibration, bit masks, output slots) are immediates and its stages are
  // scheduled without the loop's bookkeeping: on the Cortex-A9 that is about a sixth of the
  // tick (make pil). The interpolation and watchdog loop is left rolled: unrolled, its
  // branches spill registers and it costs more than it saves.
#pragma GCC unroll kChannels
  for (int i = 0; i < kChannels; ++i) sample(c, t, s.ch[i], i, code[i], out, s.open_pot);

  // Stage 4: adopt the posted setpoint (interpolating from where the reference is now), then
  // advance the interpolation.
  const bool setpoint = in.run && in.has_setpoint;
  if (setpoint) s.ticks_since_setpoint = 0U;
  if (in.run && !setpoint) s.ticks_since_setpoint = saturating_increment(s.ticks_since_setpoint);
  if (in.run && s.ticks_since_setpoint > c.stale_ticks) s.stale_setpoint = true;

  // This tick's error (soft-banded reference - position), formed once: the watchdogs and the
  // PI both use it. Raw, because an array of Position is zeroed every tick (its default
  // constructor is zero) before the loop below writes it: a dozen stores for nothing. The
  // soft-banded reference goes straight to out.reference for the same reason.
  std::int32_t error_raw[kChannels];
  // Adopted in a loop of its own: inside the next one, the compiler would give the
  // adopting path its own constant weight, and the merged weight is then too wide for a
  // single 32 x 32 -> 64 multiply on the Cortex-A9.
  if (setpoint) {
#pragma GCC unroll kChannels
    for (int i = 0; i < kChannels; ++i) {
      ChannelState& ch = s.ch[i];
      ch.ref_from = ch.reference;
      ch.ref_to = in.setpoint.target[i];
      ch.rate = in.setpoint.rate[i];
      ch.duty_ff = in.setpoint.duty_ff[i];
      ch.interp_tick = 0U;
    }
  }
  if (in.run) {
    advance<true>(c, t, s, out, error_raw);
  } else {
    advance<false>(c, t, s, out, error_raw);
  }

  const bool fault = s.open_pot != 0U || s.tracking != 0U || s.stale_setpoint;
  const Pi::gains g = pi_gains(c, t);
#pragma GCC unroll kChannels
  for (int i = 0; i < kChannels; ++i) {
    ChannelState& ch = s.ch[i];
    if (ch.primed) out.primed |= bit(i);
    if (!in.run || fault || !ch.primed) {
      follow_leg(ch);
      out.reference[i] = ch.reference;
      out.duty[i] = Duty{};
    } else {
      const Position error = Position::from_fitting_raw(error_raw[i]);
      ch.holding = ch.rate.raw() == 0 && abs_position(error) <= (ch.holding ? t.hold_leave : t.hold_enter);
      if (ch.holding) out.holding |= bit(i);
      bool saturated = false;
      bool soft_limited = false;
      out.duty[i] = control(c, t, g, ch, error, saturated, soft_limited);
      if (saturated) out.saturated |= bit(i);
      if (soft_limited) out.soft_limited |= bit(i);
    }
    out.position[i] = ch.position;
    out.velocity[i] = ch.velocity;
  }
  if (!in.run) s.ticks_since_setpoint = 0U;
  out.open_pot = s.open_pot;
  out.tracking = s.tracking;
  out.stale_setpoint = s.stale_setpoint;
}

}  // namespace
}  // namespace stewart::fastloop::step_impl
