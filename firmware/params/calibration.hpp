// Parameters of the automatic calibration (runtime/calibration_routine.hpp): how hard and
// how long it drives the legs into their end stops, when it calls a leg stalled, and what it
// accepts as a potentiometer. The same in every profile: they belong to the actuators and
// the converter of ../shared/reference/hardware.md. Codes of the 12-bit converter; times in
// slow steps of 10 ms (the routine runs in the slow step, on the codes the tick samples).
#pragma once

namespace stewart::params {

struct CalibrationParams {
  double duty;               // |open-loop duty| towards a stop
  int ramp_steps;            // from 0 to `duty` over this many steps (no jolt at the start)
  int window_steps;          // the codes are averaged over windows of this many steps ...
  int still_codes;           // ... and a leg whose window mean moved less than this ...
  int still_windows;         // ... for this many windows in a row has reached its stop
  int measure_steps;         // then the code is averaged over this many more steps (still
                             //   pushing, so that the stop and not the load holds the leg)
  int rest_steps;            // all drives off between the two directions
  int phase_timeout_steps;   // a leg that has not stopped by then fails
  int span_min_codes;        // extended - retracted must lie in this range
  int span_max_codes;
};

inline constexpr CalibrationParams kCalibration{
    0.5,    // ~18 mm/s on a free leg (params/fastloop.hpp): the 200 mm stroke in ~11 s, and
            //   at the stop the motor takes half its stall current
    10,     // 0.1 s
    10,     // 0.1 s: 33 codes of travel at 18 mm/s; the mean of 10 codes of 1 LSB rms noise
            //   is good to 0.3 code, so a difference of two means to ~0.45 code rms
    3,      // ~10 % of the travel a moving leg makes in a window, and 6.7 sigma of the noise
    3,      // 0.3 s
    50,     // 0.5 s: the mean of 50 codes is good to 0.14 code rms
    20,     // 0.2 s: no reversal of a loaded screw at speed
    2500,   // 25 s: the full stroke at half speed (a heavily loaded leg), with margin
    3317,   // the nominal span, 205 .. 3890 (0.25 .. 4.75 V of 5 V), is 3685 codes: +-10 %,
    4054,   //   well beyond the 1 % nonlinearity and what the end resistances of one part
            //   type spread; a shorter span is a leg that did not travel the whole stroke
};

}  // namespace stewart::params
