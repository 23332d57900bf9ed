// The automatic potentiometer calibration (the `calibrate` command, ARCHITECTURE.md 11):
// with the platform free, all six legs are driven together in open loop, slowly, into their
// retracted end stops and then their extended ones; each stop is found from the pot codes
// alone, and the code there becomes the leg's adc_code_retracted / adc_code_extended.
//
//   retracting  every leg at -duty (ramped up) until its codes stand still, then its code
//               is averaged while it still pushes, and its drive goes off
//   reversing   every drive off for a moment
//   extending   the same at +duty
//   then each leg is judged: it stopped within the timeout, moved the right way, travelled,
//   and its span lies in the datasheet's range; if one did not -> failed
//   centring    all drives off for a moment, then every leg at -duty until its code is at
//               the middle of its new span, so that the platform is left near its home pose
//               rather than at the top of its travel -> passed
//
// Each leg's codes pass a three-sample median first, which removes a lone spike of a dirty
// wiper. A code outside the converter's valid band is left out here: an open pot is the fast
// loop's to detect, and its fault aborts the run like any other. Anything else that
// happens (a fault, a disarm, a lost link) is the Firmware's to notice:
// it calls abort(), the duties are zero from then on, and the calibration in use stays.
// Pure logic at the slow step's rate on raw codes, no clock and no I/O: the Firmware feeds
// it the codes its tick sampled and applies the duties it returns (runtime/firmware.hpp).
#pragma once

#include <cstdint>

#include "params/calibration.hpp"
#include "params/fastloop.hpp"

namespace stewart::runtime {

inline constexpr int kCalLegs = params::kFastChannels;

enum class CalPhase : std::uint8_t {
  none = 0,        // never run since boot
  retracting = 1,
  reversing = 2,
  extending = 3,
  centring = 4,
  passed = 5,      // every leg passed: the Firmware applied (and saves) the codes
  failed = 6,      // a leg failed (leg results say which and why): nothing applied
  aborted = 7,     // stopped early (reason says why): nothing applied
};
const char* to_string(CalPhase p) noexcept;

// Why it ended other than passed, or what followed a pass.
enum class CalReason : std::uint8_t {
  none = 0,
  legs = 1,            // one or more legs failed
  fault = 2,           // a fault was raised during the run
  disarm = 3,          // the operator stopped it
  link_lost = 4,       // no heartbeat for the link-loss timeout
  inconsistent = 5,    // the measured set broke a parameter rule (docs/parameters.md)
  // passed and applied, but the save failed (the new codes are unsaved):
  storage_failed = 6,  // a value reported in telemetry's cal_reason, not an exception (none here)
};
const char* to_string(CalReason r) noexcept;

enum class CalLegResult : std::uint8_t {
  pending = 0,
  ok = 1,
  no_stop = 2,     // still moving when the phase timed out
  no_travel = 3,   // the two stops are the same place: no motion (motor, wiring, supply)
  reversed = 4,    // the code falls as the leg extends: motor or pot wires swapped
  span = 5,        // the span is outside the datasheet's range
};
const char* to_string(CalLegResult r) noexcept;

struct CalDuty {
  alignas(4) std::int16_t duty_q15[kCalLegs];
};

class CalibrationRoutine {
 public:
  explicit CalibrationRoutine(const params::CalibrationParams& p = params::kCalibration,
                              const params::FastLoop& f = params::kFastLoop) noexcept;

  void start() noexcept;
  // One slow step on the codes the tick sampled (raw register values): writes the duties
  // to drive. Outside a run they are zero.
  void step(const std::uint16_t (&code)[kCalLegs], CalDuty& out) noexcept;
  void abort(CalReason why) noexcept;
  // After a pass, what became of it: not applied (inconsistent: the phase becomes failed),
  // or applied but not saved (storage_failed).
  void mark(CalReason why) noexcept;

  bool running() const noexcept {
    return phase_ == CalPhase::retracting || phase_ == CalPhase::reversing || phase_ == CalPhase::extending ||
           phase_ == CalPhase::centring;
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
    std::uint16_t recent[2];     // the two valid codes before this one (the median filter)
    std::uint8_t recent_n;
    std::int32_t window_sum;
    std::int32_t prev_window_sum;
    std::uint16_t window_n;
    std::uint16_t still;         // windows in a row without motion
    bool has_prev;
    bool measuring;
    bool done;
    std::int32_t measure_sum;
    std::uint16_t measure_n;
    std::uint16_t measure_steps;
  };

  void begin_phase(CalPhase p) noexcept;
  void step_leg(int i, std::uint16_t code) noexcept;
  void judge() noexcept;
  void step_centring(const std::uint16_t (&code)[kCalLegs], CalDuty& out) noexcept;
  std::int16_t ramped_duty(std::uint32_t drive_steps) const noexcept;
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
  std::uint32_t phase_steps_ = 0;
  std::uint32_t steps_ = 0;
};

}  // namespace stewart::runtime
