// The automatic potentiometer calibration (the `calibrate` command, docs/architecture.md 11):
// each stop is found from the pot codes alone, and the code there becomes the leg's
// adc_code_retracted / adc_code_extended. It starts from wherever the platform stands and
// carries whatever load is on it:
//
//   retracting  every leg follows a target code that moves inwards from where it is; the
//               six targets move together, so that the platform comes down level instead
//               of tilting as the lighter legs outrun the loaded ones (the legs bind before
//               their stops when it tilts); a leg standing still while far behind its
//               target pushes against its stop: its code is averaged while it still pushes,
//               then it is held just off the stop
//   reversing   every leg held for a moment
//   extending   the same outwards, from the six retracted stops (the same true length, so
//               that equal steps of code keep the platform level up to the pots' mismatch)
//   then each leg is judged: it stopped within the timeout, moved the right way, travelled,
//               and its span lies in the datasheet's range; if one did not -> failed
//   homing      every leg to its home code by the new calibration, along a straight line
//               in code that all six finish together, then the drives off: the platform
//               is left at its home pose -> passed
//
// Closed loop on the codes: a leg's duty is proportional to its lag behind its target and
// never more than `duty`, so a loaded leg gets the duty its load needs; the targets wait for
// a leg that falls behind. Each leg's codes pass a three-sample median first, which removes
// a lone spike of a dirty wiper. A code outside the converter's valid band is left out
// here: an open pot is the fast loop's to detect, and its fault aborts the run like any
// other. Anything else that happens (a fault, a disarm, a lost link) is the Firmware's to
// notice: it calls abort(), the duties are zero from then on, and the calibration in use
// stays. Pure logic at the slow step's rate on raw codes, no clock and no I/O: the Firmware
// feeds it the codes its tick sampled and applies the duties it returns
// (runtime/firmware.hpp).
#pragma once

#include <cstdint>

#include "params/calibration.hpp"
#include "params/fastloop.hpp"

namespace stewart::runtime {

inline constexpr int kCalLegs = params::kFastChannels;

enum class CalPhase : std::uint8_t {
  none = 0,  // never run since boot
  retracting = 1,
  reversing = 2,
  extending = 3,
  homing = 4,   // to the home pose, by the codes this run found
  passed = 5,   // every leg passed: the Firmware applied (and saves) the codes
  failed = 6,   // a leg failed (leg results say which and why): nothing applied
  aborted = 7,  // stopped early (reason says why): nothing applied
};
const char* to_string(CalPhase p) noexcept;

// Why it ended other than passed, or what followed a pass.
enum class CalReason : std::uint8_t {
  none = 0,
  legs = 1,          // one or more legs failed
  fault = 2,         // a fault was raised during the run
  disarm = 3,        // the operator stopped it
  link_lost = 4,     // no heartbeat for the link-loss timeout
  inconsistent = 5,  // the measured set broke a parameter rule (docs/parameters.md)
  // passed and applied, but the save failed (the new codes are unsaved):
  storage_failed = 6,  // a value reported in telemetry's cal_reason, not an exception (none here)
};
const char* to_string(CalReason r) noexcept;

enum class CalLegResult : std::uint8_t {
  pending = 0,
  ok = 1,
  no_stop = 2,    // still moving when the phase timed out
  no_travel = 3,  // the two stops are the same place: no motion (motor, wiring, supply)
  reversed = 4,   // the code falls as the leg extends: motor or pot wires swapped
  span = 5,       // the span is outside the datasheet's range
};
const char* to_string(CalLegResult r) noexcept;

struct CalDuty {
  alignas(4) std::int16_t duty_q15[kCalLegs];
};

class CalibrationRoutine {
 public:
  explicit CalibrationRoutine(const params::CalibrationParams& p = params::kCalibration,
                              const params::FastLoop& f = params::kFastLoop) noexcept;

  // home_fraction[i]: leg i's length at the home pose as a fraction of its stroke, 0..1.
  void start(const double (&home_fraction)[kCalLegs]) noexcept;
  // One slow step on the codes the tick sampled (raw register values): writes the duties
  // to drive. Outside a run they are zero.
  void step(const std::uint16_t (&code)[kCalLegs], CalDuty& out) noexcept;
  void abort(CalReason why) noexcept;
  // After a pass, what became of it: not applied (inconsistent: the phase becomes failed),
  // or applied but not saved (storage_failed).
  void mark(CalReason why) noexcept;

  bool running() const noexcept {
    return phase_ == CalPhase::retracting || phase_ == CalPhase::reversing || phase_ == CalPhase::extending ||
           phase_ == CalPhase::homing;
  }
  CalPhase phase() const noexcept { return phase_; }
  CalReason reason() const noexcept { return reason_; }
  // Bit i: leg i has found its stop in the current direction.
  std::uint8_t stopped() const noexcept { return stopped_; }
  CalLegResult result(int leg) const noexcept { return result_[leg]; }
  // The measured codes (0 until measured), whole codes as the parameters hold them.
  std::uint16_t retracted_code(int leg) const noexcept { return retracted_[leg]; }
  std::uint16_t extended_code(int leg) const noexcept { return extended_[leg]; }
  std::uint32_t steps() const noexcept { return steps_; }

 private:
  struct Leg {
    std::uint16_t recent[2];  // the two valid codes before this one (the median filter)
    std::uint8_t recent_n;
    bool has_code;
    double code;    // the last filtered code
    double target;  // the code it follows
    double from;    // homing: the code it started from
    std::int32_t window_sum;
    std::int32_t prev_window_sum;
    std::uint16_t window_n;
    std::uint16_t still;  // windows in a row without motion
    bool has_prev;
    bool measuring;
    bool done;
    std::int32_t measure_sum;
    std::uint16_t measure_n;
    std::uint16_t measure_steps;
  };

  void begin_phase(CalPhase p) noexcept;
  void filter(int i, std::uint16_t raw) noexcept;
  void watch_stop(int i) noexcept;
  void judge() noexcept;
  void begin_homing() noexcept;
  void step_homing() noexcept;
  // Moves the targets of the legs still moving by one step along `sign`, unless one lags.
  void advance(int sign) noexcept;
  double speed() const noexcept;
  bool lagging() const noexcept;
  void drive(CalDuty& out) const noexcept;
  bool valid(int code) const noexcept { return code > open_low_ && code < open_high_; }

  params::CalibrationParams p_;
  int open_low_;
  int open_high_;
  CalPhase phase_ = CalPhase::none;
  CalReason reason_ = CalReason::none;
  std::uint8_t stopped_ = 0;
  CalLegResult result_[kCalLegs] = {};
  std::uint16_t retracted_[kCalLegs] = {};
  std::uint16_t extended_[kCalLegs] = {};
  Leg leg_[kCalLegs] = {};
  double home_fraction_[kCalLegs] = {};
  double homing_s_ = 0.0;  // homing: how far along the line, 0..1
  std::uint32_t phase_steps_ = 0;
  std::uint32_t moving_steps_ = 0;  // steps in this phase the targets moved
  std::uint32_t steps_ = 0;
};

}  // namespace stewart::runtime
