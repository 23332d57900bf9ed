// The calibration routine alone, on six simulated legs: each moves at a speed proportional
// to its duty between two hard stops and reads through a pot of known end codes with
// Gaussian noise, sampled once per slow step as the Firmware feeds it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>

#include "runtime/calibration_routine.hpp"

namespace stewart::runtime {
namespace {

constexpr const params::CalibrationParams& kP = params::kCalibration;

struct Legs {
  double x[6] = {0.5, 0.5, 0.5, 0.5, 0.5, 0.5};  // stroke fraction, 0 = retracted
  double retracted_code[6] = {320, 210, 95, 150, 260, 180};
  double extended_code[6] = {3950, 3900, 3700, 3870, 4000, 3800};
  double speed_per_duty = 0.09 * 2.0;  // stroke per second at full duty (a 200 mm leg: 36 mm/s)
  double stop_at[6] = {1, 1, 1, 1, 1, 1};  // a jam: the leg cannot extend beyond this
  int sign[6] = {1, 1, 1, 1, 1, 1};        // -1: motor wires swapped
  bool dead[6] = {};                       // no motion at all
  double noise_codes = 1.0;
  std::mt19937 rng{7};
  int spike_every = 0;                     // a random code every this many samples (0: none)
  int samples = 0;

  void apply(const CalDuty& d) {
    for (int i = 0; i < 6; ++i) {
      if (dead[i]) continue;
      x[i] += sign[i] * d.duty_q15[i] / 32768.0 * speed_per_duty * 0.01;
      x[i] = std::fmin(stop_at[i], std::fmax(0.0, x[i]));
    }
  }
  void codes(std::uint16_t (&out)[6]) {
    std::normal_distribution<double> n(0.0, noise_codes);
    ++samples;
    for (int i = 0; i < 6; ++i) {
      double c = retracted_code[i] + x[i] * (extended_code[i] - retracted_code[i]) + n(rng);
      if (spike_every > 0 && samples % spike_every == 0) c = static_cast<double>(rng() % 4096);
      out[i] = static_cast<std::uint16_t>(std::lround(std::fmin(4095.0, std::fmax(0.0, c))));
    }
  }
};

// Runs the routine to its end (or `limit` steps); returns the steps taken.
int run(CalibrationRoutine& r, Legs& legs, int limit = 20000) {
  int k = 0;
  for (; k < limit && r.running(); ++k) {
    std::uint16_t c[6];
    legs.codes(c);
    CalDuty d;
    r.step(c, d);
    for (std::int16_t v : d.duty_q15) EXPECT_LE(std::abs(v), static_cast<int>(kP.duty * 32768.0) + 1);
    legs.apply(d);
  }
  return k;
}

TEST(CalibrationRoutine, FindsEveryStopWithinHalfACodeAndLeavesTheLegsInTheMiddle) {
  CalibrationRoutine r;
  Legs legs;
  EXPECT_EQ(r.phase(), CalPhase::none);
  r.start();
  EXPECT_TRUE(r.running());
  run(r, legs);
  ASSERT_EQ(r.phase(), CalPhase::passed) << to_string(r.reason());
  EXPECT_EQ(r.reason(), CalReason::none);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(r.result(i), CalLegResult::ok) << i;
    // 50 samples of 1-code noise: the mean is good to 0.14 code rms, so 0.5 code after
    // rounding holds with a wide margin.
    EXPECT_NEAR(r.retracted_code(i), legs.retracted_code[i], 1.0) << i;
    EXPECT_NEAR(r.extended_code(i), legs.extended_code[i], 1.0) << i;
    // Centring stops when a sample reaches the middle: one step of travel past it at most.
    EXPECT_NEAR(legs.x[i], 0.5, 0.02) << i;
  }
  CalDuty d;
  std::uint16_t c[6];
  legs.codes(c);
  r.step(c, d);
  for (std::int16_t v : d.duty_q15) EXPECT_EQ(v, 0);
}

TEST(CalibrationRoutine, RampsTheDutyUpAndDrivesInwardsFirst) {
  CalibrationRoutine r;
  Legs legs;
  r.start();
  int last = 0;
  for (int k = 0; k < kP.ramp_steps + 5; ++k) {
    std::uint16_t c[6];
    legs.codes(c);
    CalDuty d;
    r.step(c, d);
    EXPECT_LE(d.duty_q15[0], 0) << k;               // retracting
    EXPECT_GE(-d.duty_q15[0], last) << k;           // never less than the step before
    EXPECT_LE(-d.duty_q15[0] - last, 32768 / kP.ramp_steps + 1) << k;
    last = -d.duty_q15[0];
    legs.apply(d);
  }
  EXPECT_EQ(last, static_cast<int>(kP.duty * 32768.0));
  EXPECT_EQ(r.phase(), CalPhase::retracting);
}

TEST(CalibrationRoutine, NamesEachBadLegAndAppliesNothing) {
  CalibrationRoutine r;
  Legs legs;
  legs.sign[1] = -1;       // motor wires swapped
  legs.dead[2] = true;     // no motion
  legs.stop_at[4] = 0.8;   // jammed at 80 % of the stroke
  r.start();
  run(r, legs);
  EXPECT_EQ(r.phase(), CalPhase::failed);
  EXPECT_EQ(r.reason(), CalReason::legs);
  EXPECT_EQ(r.result(0), CalLegResult::ok);
  EXPECT_EQ(r.result(1), CalLegResult::reversed);
  EXPECT_EQ(r.result(2), CalLegResult::no_travel);
  EXPECT_EQ(r.result(3), CalLegResult::ok);
  EXPECT_EQ(r.result(4), CalLegResult::span);
  EXPECT_EQ(r.result(5), CalLegResult::ok);
  EXPECT_FALSE(r.running());
}

TEST(CalibrationRoutine, ALegThatNeverStopsTimesOut) {
  CalibrationRoutine r;
  Legs legs;
  // A pot whose wiper slips: its code keeps moving though the leg is at its stop.
  r.start();
  int k = 0;
  for (; k < 20000 && r.running(); ++k) {
    std::uint16_t c[6];
    legs.codes(c);
    c[3] = static_cast<std::uint16_t>(1000 + (k * 7) % 2000);
    CalDuty d;
    r.step(c, d);
    legs.apply(d);
  }
  EXPECT_EQ(r.phase(), CalPhase::failed);
  EXPECT_EQ(r.result(3), CalLegResult::no_stop);
  EXPECT_EQ(r.retracted_code(3), 0);
  // Both directions ran to their timeout.
  EXPECT_GE(k, 2 * kP.phase_timeout_steps);
  EXPECT_LE(k, 2 * kP.phase_timeout_steps + kP.rest_steps + 2);
}

TEST(CalibrationRoutine, SpikesAndInvalidCodesAreLeftOut) {
  CalibrationRoutine r;
  Legs legs;
  legs.spike_every = 17;
  r.start();
  int k = 0;
  for (; k < 20000 && r.running(); ++k) {
    std::uint16_t c[6];
    legs.codes(c);
    if (k % 13 == 0) c[0] = 4095;  // beyond the valid band
    CalDuty d;
    r.step(c, d);
    legs.apply(d);
  }
  ASSERT_EQ(r.phase(), CalPhase::passed);
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(r.retracted_code(i), legs.retracted_code[i], 1.0) << i;
    EXPECT_NEAR(r.extended_code(i), legs.extended_code[i], 1.0) << i;
  }
}

TEST(CalibrationRoutine, AbortStopsAtOnceAndKeepsItsReason) {
  CalibrationRoutine r;
  Legs legs;
  r.start();
  for (int k = 0; k < 300; ++k) {
    std::uint16_t c[6];
    legs.codes(c);
    CalDuty d;
    r.step(c, d);
    legs.apply(d);
  }
  ASSERT_TRUE(r.running());
  r.abort(CalReason::disarm);
  EXPECT_EQ(r.phase(), CalPhase::aborted);
  EXPECT_EQ(r.reason(), CalReason::disarm);
  std::uint16_t c[6];
  legs.codes(c);
  CalDuty d;
  r.step(c, d);
  for (std::int16_t v : d.duty_q15) EXPECT_EQ(v, 0);
  // Once ended, neither another abort nor a mark changes what it says.
  r.abort(CalReason::fault);
  r.mark(CalReason::storage_failed);
  EXPECT_EQ(r.reason(), CalReason::disarm);
}

TEST(CalibrationRoutine, AMarkAfterAPassSaysWhatBecameOfIt) {
  CalibrationRoutine r;
  Legs legs;
  r.start();
  run(r, legs);
  ASSERT_EQ(r.phase(), CalPhase::passed);
  r.mark(CalReason::storage_failed);
  EXPECT_EQ(r.phase(), CalPhase::passed);
  EXPECT_EQ(r.reason(), CalReason::storage_failed);
  r.mark(CalReason::inconsistent);
  EXPECT_EQ(r.phase(), CalPhase::failed);
  // A new run starts clean.
  r.start();
  EXPECT_EQ(r.phase(), CalPhase::retracting);
  EXPECT_EQ(r.reason(), CalReason::none);
  EXPECT_EQ(r.retracted_code(0), 0);
  EXPECT_EQ(r.result(0), CalLegResult::pending);
}

TEST(CalibrationRoutine, NamesAreDistinct) {
  for (int a = 0; a <= 7; ++a) {
    EXPECT_STRNE(to_string(static_cast<CalPhase>(a)), "unknown") << a;
    for (int b = 0; b < a; ++b) EXPECT_STRNE(to_string(static_cast<CalPhase>(a)), to_string(static_cast<CalPhase>(b)));
  }
  for (int a = 0; a <= 6; ++a) EXPECT_STRNE(to_string(static_cast<CalReason>(a)), "unknown") << a;
  for (int a = 0; a <= 5; ++a) EXPECT_STRNE(to_string(static_cast<CalLegResult>(a)), "unknown") << a;
  EXPECT_STREQ(to_string(static_cast<CalPhase>(8)), "unknown");
}

}  // namespace
}  // namespace stewart::runtime
