// The fixed-point formats of the 1 kHz actuator loop, declared once. Every stored signal
// saturates (nothing in the loop wraps); products and sums between them are exact (fx), so
// the only places a value can change are the conversions named in fast_loop.cpp, each into
// one of these types with the rounding and overflow modes below.
//
// Position, velocity and the integrator have 28 bits so that, on a 32-bit core, a difference
// of two positions, the filters' and the integrator's rounded steps and their sums fit 32
// bits, which fx then computes in 32-bit arithmetic (one ssat for a range check instead of
// eight instructions; fx::add_rounded). The resolutions stay far finer than what they
// carry: one ADC code is 54 um of stroke, and the integrator's LSB is 1.5e-8 of duty, the
// step ki e makes for an error of 7e-8 m.
//
// Positions are stroke coordinates: 0 = fully retracted, kFastLoop.stroke_m = extended.
//
// | signal             | type                 | range         | resolution | unit          |
// |--------------------|----------------------|---------------|------------|---------------|
// | adc code           | ufixed<12,12>        | 0 .. 4095     | 1          | code          |
// | calibration gain   | ufixed<18,-13>       | 0 .. 0.000122 | 4.66e-10   | m/code        |
// | position           | fixed<28,1> rnd      | -1 .. 1       | 7.45e-09   | m             |
// | velocity           | fixed<28,4> rnd      | -8 .. 8       | 5.96e-08   | m/s           |
// | filter coefficient | ufixed<16,0>         | 0 .. 1        | 1.53e-05   | per tick      |
// | interp. weight     | ufixed<17,1>         | 0 .. 2        | 1.53e-05   | 1             |
// | kp                 | ufixed<16,11>        | 0 .. 2048     | 0.0312     | duty/m        |
// | ki                 | ufixed<16,4>         | 0 .. 16       | 0.000244   | duty/(m tick) |
// | kv                 | ufixed<16,8>         | 0 .. 256      | 0.00391    | duty/(m/s)    |
// | duty               | fixed<16,1> rnd_conv | -1 .. 1       | 3.05e-05   | 1 (Q1.15)     |
// | integrator         | fixed<28,2> trn      | -2 .. 2       | 1.49e-08   | duty          |
//
// Ranges are the closed ranges of representable values (the top one an LSB below the power
// of two shown, except for integer formats). kSignals below is the same table as data;
// tests/fastloop/ranges_test.cpp checks it against the types and this comment's rows.
#pragma once

#include <fixedpoint/fixed.hpp>

namespace stewart::fastloop {

using AdcCode = fx::ufixed<12, 12, fx::q_mode::trn, fx::o_mode::sat>;
using CalGain = fx::ufixed<18, -13, fx::q_mode::rnd, fx::o_mode::sat>;
using Position = fx::fixed<28, 1, fx::q_mode::rnd, fx::o_mode::sat>;
using Velocity = fx::fixed<28, 4, fx::q_mode::rnd, fx::o_mode::sat>;
using FilterCoef = fx::ufixed<16, 0, fx::q_mode::rnd, fx::o_mode::sat>;
using Weight = fx::ufixed<17, 1, fx::q_mode::rnd, fx::o_mode::sat>;
using Kp = fx::ufixed<16, 11, fx::q_mode::rnd, fx::o_mode::sat>;
using Ki = fx::ufixed<16, 4, fx::q_mode::rnd, fx::o_mode::sat>;
using Kv = fx::ufixed<16, 8, fx::q_mode::rnd, fx::o_mode::sat>;
using Duty = fx::fixed<16, 1, fx::q_mode::rnd_conv, fx::o_mode::sat>;
using Integ = fx::fixed<28, 2, fx::q_mode::trn, fx::o_mode::sat>;
// The tick rate as an exact integer multiplier (differentiation without division).
using TickRate = fx::ufixed<11, 11, fx::q_mode::trn, fx::o_mode::sat>;

struct SignalInfo {
  const char* name;
  const char* type;  // as written in the table above
  int width;
  int iwidth;
  bool is_signed;
  bool saturates;
  const char* unit;
  const char* meaning;
};

template <class T>
constexpr SignalInfo signal_info(const char* name, const char* type, const char* unit, const char* meaning) {
  return SignalInfo{name, type, T::width, T::iwidth, T::is_signed, T::overflow != fx::o_mode::wrap, unit, meaning};
}

inline constexpr SignalInfo kSignals[] = {
    signal_info<AdcCode>("adc code", "ufixed<12,12>", "code", "converter output; codes above 4095 are invalid"),
    signal_info<CalGain>("calibration gain", "ufixed<18,-13>", "m/code", "stroke per code, per channel"),
    signal_info<Position>("position", "fixed<28,1> rnd", "m", "stroke, filtered stroke, reference, targets, errors"),
    signal_info<Velocity>("velocity", "fixed<28,4> rnd", "m/s",
                          "differentiated and filtered stroke, slow-loop leg rate"),
    signal_info<FilterCoef>("filter coefficient", "ufixed<16,0>", "per tick", "1 - exp(-2 pi f_c / f_tick)"),
    signal_info<Weight>("interp. weight", "ufixed<17,1>", "1", "share of the previous target left at tick k of 10"),
    signal_info<Kp>("kp", "ufixed<16,11>", "duty/m", "proportional gain"),
    signal_info<Ki>("ki", "ufixed<16,4>", "duty/(m tick)", "integral gain times the tick"),
    signal_info<Kv>("kv", "ufixed<16,8>", "duty/(m/s)", "gain on the leg-rate error"),
    signal_info<Duty>("duty", "fixed<16,1> rnd_conv", "1 (Q1.15)",
                      "PWM duty, sign = direction; limits, slew, feed-forward"),
    signal_info<Integ>("integrator", "fixed<28,2> trn", "duty", "PI integrator state"),
};

}  // namespace stewart::fastloop
