// The 1 kHz actuator loop (docs/architecture.md 3): six channels in one pure step over
// fixed-width integers, written so that it could move into programmable logic. Per channel:
//   1. validate the ADC code (outside (open_low, open_high) for open_pot_ticks: open pot)
//   2. calibrated stroke       s = (code - offset) * gain
//   3. filtered position       p += a_p (s - p)
//      filtered velocity       v += a_v ((p - p_prev) f_tick - v)
//   4. reference               interpolated from the previous to the latest slow-loop target
//                              over ten ticks, then held; limited to the soft stroke band
//   5. duty                    hold: zero (through the limits below; the integrator frozen) while
//                              the setpoint's rate is exactly 0 and |reference - p| came
//                              within hold_enter and stayed within hold_leave;
//                              otherwise PI on (reference - p) with clamping anti-windup, plus the
//                              feed-forward duty_ff + kv (rate - v) from the slow loop;
//                              limited to +-duty_limit, to duty_slew per tick, and to no
//                              outward push inside the soft stroke limits; the integrator
//                              sees every one of those limits (no windup against any)
//   6. watchdogs               |reference - p| > tracking_limit for tracking_ticks,
//                              running without a setpoint for more than stale_ticks
// A fault (open pot, tracking, stale setpoint) is latched in the state and makes every duty
// zero in the tick that detects it and in every tick after, until clear_faults.
//
// Formats: fastloop/signals.hpp. Parameters: params/fastloop.hpp via fastloop/config.hpp.
#pragma once

#include <cstdint>

#include <fixedpoint/control.hpp>

#include "fastloop/config.hpp"
#include "fastloop/signals.hpp"

namespace stewart::fastloop {

using Pi = fx::pi<Position, Duty, Integ, Kp, Ki, fx::anti_windup::clamping>;

// What the slow loop posts for one period: per leg the stroke target at the end of the
// period, the leg rate there, and the duty feed-forward.
struct Setpoint {
  Position target[kChannels];
  Velocity rate[kChannels];
  Duty duty_ff[kChannels];
};

struct FastInputs {
  std::uint16_t adc_code[kChannels];  // raw register values; above 4095 is invalid
  bool run;                           // the supervisor is in RUN; otherwise duties are 0 and the
                                      // reference and integrator follow the legs (bumpless start)
  bool has_setpoint;                  // a freshly posted setpoint is adopted this tick
  Setpoint setpoint;
};

struct ChannelState {
  Position position;  // filtered
  Position position_prev;
  Velocity velocity;   // filtered
  Position reference;  // this tick's interpolated reference (before the soft band)
  Position ref_from;   // interpolation endpoints
  Position ref_to;
  Velocity rate;
  Duty duty_ff;
  Duty duty;  // last output (slew limit)
  Pi::state pi;
  std::uint8_t interp_tick;      // 0 .. kInterpolationTicks
  std::uint8_t invalid_ticks;    // consecutive invalid codes
  std::uint16_t tracking_ticks;  // consecutive ticks beyond the tracking limit
  std::uint16_t stall_ticks;     // consecutive ticks pushing hard without moving
  Position stall_origin;         // where the current push started
  // stall_origin + stall_travel and + stall_travel_neg (raw): the window a push stays in while
  // the leg has not moved, formed when the push starts and when the tuning changes.
  std::int32_t stall_above_raw;
  std::int32_t stall_below_raw;
  bool primed;   // a valid code has been seen
  bool holding;  // at rest inside the hold band: zero duty, integrator frozen
};

struct FastState {
  ChannelState ch[kChannels];
  std::uint16_t ticks_since_setpoint;
  std::uint8_t open_pot;  // latched fault bits, one per channel
  std::uint8_t tracking;  // latched fault bits, one per channel
  bool stale_setpoint;    // latched
  // The tuning fast_step_built_in steps with (the parameter store's, replaced whole between
  // ticks). Kept with the state so that the 1 kHz step reaches both from one base register:
  // a separate reference costs the Cortex-A9 tick ~70 instructions of register spills.
  // Replaced by retune() (or, where the copy matters, in place and then rebase_stall_windows()).
  Tuning tune;
};

// After s.tune changed: each channel's stall window from its origin and the new travel, as
// the fabric's fast loop, which keeps the origin, judges a push under the new tuning.
void rebase_stall_windows(FastState& s) noexcept;
// New tuning for the state: replaced whole, and the stall windows rebased on it.
void retune(FastState& s, const Tuning& t) noexcept;

struct FastOutputs {
  Duty duty[kChannels];
  Position position[kChannels];  // filtered stroke (what the slow loop reads)
  Velocity velocity[kChannels];
  Position reference[kChannels];
  std::uint8_t invalid_code;  // bit i: channel i's code was invalid this tick
  std::uint8_t open_pot;      // latched faults, as in FastState
  std::uint8_t tracking;
  bool stale_setpoint;
  std::uint8_t saturated;     // bit i: channel i's duty was limited (any limit)
  std::uint8_t soft_limited;  // bit i: a soft stroke limit blocked channel i's push
  std::uint8_t holding;       // bit i: channel i holds (at rest in its band)
  std::uint8_t primed;        // bit i: channel i has a position
  bool fault() const { return open_pot != 0U || tracking != 0U || stale_setpoint; }
};

// The state before the first tick: nothing primed, no fault.
FastState initial_fast_state() noexcept;

// Writes every field of `out` (the firmware passes the outputs it keeps, so that nothing is
// copied on the 1 kHz path).
void fast_step(const FastConfig& c, FastState& s, const FastInputs& in, FastOutputs& out) noexcept;

// The firmware's step: kFastConfig (params/fastloop.hpp) with its fixed part compiled in
// as constants, as a synthesised FPGA block would have them, and its tunable part s.tune (the
// parameter store's calibration, gains, filters, thresholds and soft limits) read at run
// time. The result is the same as fast_step with kFastConfig whose tunable fields are
// s.tune's (fast_step itself ignores s.tune: its configuration is all in `c`). The codes
// come in `code`; in.adc_code is not read.
void fast_step_built_in(FastState& s, const std::uint16_t (&code)[kChannels], const FastInputs& in,
                        FastOutputs& out) noexcept;

inline FastOutputs fast_step(const FastConfig& c, FastState& s, const FastInputs& in) noexcept {
  FastOutputs out;
  fast_step(c, s, in, out);
  return out;
}

// Clears the latched faults and their counters (the supervisor does this on a clear
// command); filters and positions are kept.
void clear_fast_faults(FastState& s) noexcept;

// ---- the stages, exposed so that tests can walk their full input ranges ------------

// Valid: open_low < code < open_high (a code above the converter's range is invalid).
constexpr bool code_valid(const FastConfig& c, std::uint16_t code) noexcept {
  return code > c.open_low.raw() && code < c.open_high.raw();
}

constexpr Position calibrate(std::uint16_t code, AdcCode offset, CalGain gain) noexcept {
  return fx::convert<Position>((AdcCode::from_raw(code) - offset) * gain);
}

template <class T>
constexpr T low_pass(T y, T x, FilterCoef a) noexcept {
  return fx::add_rounded(y, a * (x - y));
}

constexpr Velocity differentiate(Position p, Position p_prev, TickRate rate) noexcept {
  return fx::convert<Velocity>((p - p_prev) * rate);
}

// to + (from - to) * w: exactly `from` for w = 1 and exactly `to` for w = 0. Written as a
// sum, not to - (to - from) * w, because add_rounded rounds the step it is given, and at a
// tie rounding -t is not -round(t).
constexpr Position interpolate(Position from, Position to, Weight w) noexcept {
  return fx::add_rounded(to, (from - to) * w);
}

}  // namespace stewart::fastloop
