// Parameters of the automatic calibration (runtime/calibration_routine.hpp): how fast and
// how hard it moves the legs, when it calls a leg stopped against its end, and what it
// accepts as a potentiometer. The same in every profile: they belong to the actuators and
// the converter of docs/hardware.md. Codes of the 12-bit converter; times in
// slow steps of 10 ms (the routine runs in the slow step, on the codes the tick samples).
#pragma once

namespace stewart::params {

struct CalibrationParams {
  double duty;                  // |duty| the routine never exceeds: what pushes a leg into a stop
  double gain_duty_per_code;    // each leg follows its target code with this proportional gain
  double speed_codes_per_step;  // the targets move together at this rate ...
  int ramp_steps;               // ... reached from 0 over this many steps (no jolt at the start)
  int lag_codes;                // the targets wait while a moving leg is further behind than this
  int push_codes;               // a leg this far behind its target and standing still is pushing
                                //   against something: its stop, or (judged later) a jam
  int window_steps;             // the codes are averaged over windows of this many steps ...
  int still_codes;              // ... and a leg whose window mean moved less than this ...
  int still_windows;            // ... for this many windows in a row stands still
  int measure_steps;            // then the code is averaged over this many more steps (still
                                //   pushing, so that the stop and not the load holds the leg)
  int back_off_codes;           // a measured leg is then held this far off its stop
  int rest_steps;               // all legs held between the two directions
  int phase_timeout_steps;      // a leg that has not stopped by then fails
  int home_tolerance_codes;     // homing ends when every leg is this close to its home code
  int span_min_codes;           // extended - retracted must lie in this range
  int span_max_codes;
};

inline constexpr CalibrationParams kCalibration{
    0.5,   // at a stop the motor takes half its stall current; a free leg runs ~18 mm/s
    0.04,  // a leg moves ~6.6 codes per step at full duty (36 mm/s, params/fastloop.hpp),
           //   so the loop's gain per step is 0.26: no overshoot with the step's delay; a
           //   25-code lag asks for the whole `duty`
    2.5,   // 13.6 mm/s: 75 % of a free leg at `duty`, so that a leg carrying 2 kg off
           //   centre and a dry screw (10 N, 3.6 mm/s less) keeps up; the stroke in 15 s
    10,    // 0.1 s
    40,    // 2.2 mm: the platform stays level within the legs' pot mismatch and this
    25,    // asks for the whole `duty`; a moving leg lags ~10 codes (its speed over the gain)
    10,    // 0.1 s: 25 codes of travel at the target speed; the mean of 10 codes of 1 LSB
           //   rms noise is good to 0.3 code, so a difference of two means to ~0.45 code rms
    3,     // ~12 % of the travel a moving leg makes in a window, and 6.7 sigma of the noise
    3,     // 0.3 s
    50,    // 0.5 s: the mean of 50 codes is good to 0.14 code rms
    20,    // 1.1 mm: off the stop, so that a held leg does not push while the others finish
    20,    // 0.2 s: no reversal of a loaded screw at speed
    4500,  // 45 s: the full stroke (3685 codes) at the target speed is 15 s; the margin is
           //   for the waits while a loaded leg catches up (3 kg and 20 N of extra friction:
           //   ~9 mm/s at `duty`, 25 s and more with the waits)
    3,     // 0.16 mm
    3317,  // the nominal span, 205 .. 3890 (0.25 .. 4.75 V of 5 V), is 3685 codes: +-10 %,
    4054,  //   well beyond the 1 % nonlinearity and what the end resistances of one part
           //   type spread; a shorter span is a leg that did not travel the whole stroke
};

}  // namespace stewart::params
