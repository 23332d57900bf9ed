// The calibration routine alone, on six simulated legs: each moves at a speed proportional
// to its duty between two hard stops and reads through a pot of known end codes with
// Gaussian noise, sampled once per slow step as the Firmware feeds it.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <cstdlib>
#include <random>

#include "runtime/calibration_routine.hpp"

namespace stewart::runtime {
namespace {

constexpr const params::CalibrationParams& kP = params::kCalibration;
// The default profile's home pose puts every leg 14 % out; one leg differs here, so that a
// routine that homed them all to one fraction would fail.
constexpr double kHome[6] = {0.142, 0.142, 0.3, 0.142, 0.142, 0.142};

struct Legs {
  double x[6] = {0.5, 0.5, 0.5, 0.5, 0.5, 0.5};  // stroke fraction, 0 = retracted
  double retracted_code[6] = {320, 210, 95, 150, 260, 180};
  double extended_code[6] = {3950, 3900, 3700, 3870, 4000, 3800};
  double speed_per_duty = 0.09 * 2.0;      // stroke per second at full duty (a 200 mm leg: 36 mm/s)
  double stop_at[6] = {1, 1, 1, 1, 1, 1};  // a jam: the leg cannot extend beyond this
  int sign[6] = {1, 1, 1, 1, 1, 1};        // -1: motor wires swapped
  bool dead[6] = {};                       // no motion at all
  double noise_codes = 1.0;
  std::mt19937 rng{7};
  int spike_every = 0;  // a random code every this many samples (0: none)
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

TEST(CalibrationRoutine, FindsEveryStopWithinHalfACodeAndLeavesTheLegsAtHome) {
  CalibrationRoutine r;
  Legs legs;
  EXPECT_EQ(r.phase(), CalPhase::none);
  r.start(kHome);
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
    // Homing ends within home_tolerance_codes (3 of ~3600) of the home code by the found
    // calibration, which is within a code of the true one.
    EXPECT_NEAR(legs.x[i], kHome[i], 5.0 / 3600.0) << i;
  }
  CalDuty d;
  std::uint16_t c[6];
  legs.codes(c);
  r.step(c, d);
  for (std::int16_t v : d.duty_q15) EXPECT_EQ(v, 0);
}

TEST(CalibrationRoutine, DrivesInwardsFirstWithoutAJolt) {
  CalibrationRoutine r;
  Legs legs;
  r.start(kHome);
  int last[6] = {};
  for (int k = 0; k < 3 * kP.ramp_steps; ++k) {
    std::uint16_t c[6];
    legs.codes(c);
    CalDuty d;
    r.step(c, d);
    for (int i = 0; i < 6; ++i) {
      EXPECT_LE(d.duty_q15[i], 1300) << k;  // inwards, but for the 1-code noise times the gain
      // The targets speed up over ramp_steps: no step in the duty larger than the gain
      // times a step's target travel and a few codes of noise.
      EXPECT_LE(std::abs(d.duty_q15[i] - last[i]), static_cast<int>(32768 * kP.gain_duty_per_code * 6)) << k;
      last[i] = d.duty_q15[i];
    }
    legs.apply(d);
  }
  for (int i = 0; i < 6; ++i) EXPECT_LT(legs.x[i], 0.5) << i;
  EXPECT_EQ(r.phase(), CalPhase::retracting);
}

// The legs move together: with one leg that can only go at half the speed of the others
// (60 %: a heavy load on it), the others wait for it rather than tilt the platform.
TEST(CalibrationRoutine, TheLegsMoveTogetherWhenOneIsSlow) {
  CalibrationRoutine r;
  Legs legs;
  double slow[6] = {1, 1, 1, 1, 0.6, 1};
  r.start(kHome);
  double worst = 0.0;
  int k = 0;
  for (; k < 20000 && r.running(); ++k) {
    std::uint16_t c[6];
    legs.codes(c);
    CalDuty d;
    r.step(c, d);
    for (int i = 0; i < 6; ++i) d.duty_q15[i] = static_cast<std::int16_t>(d.duty_q15[i] * slow[i]);
    legs.apply(d);
    if (r.phase() == CalPhase::extending) {
      const double lo = *std::min_element(legs.x, legs.x + 6);
      const double hi = *std::max_element(legs.x, legs.x + 6);
      // Until the first leg meets its stop: then the others catch up with it.
      if (hi < 0.99) worst = std::fmax(worst, hi - lo);
    }
  }
  ASSERT_EQ(r.phase(), CalPhase::passed) << to_string(r.reason());
  // lag_codes of ~3600, and the mismatch of the pots' spans (3.7 % here: equal steps of code
  // are unequal steps of stroke) over the stroke.
  EXPECT_LT(worst, static_cast<double>(kP.lag_codes) / 3600.0 + 0.04);
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(r.extended_code(i), legs.extended_code[i], 1.0) << i;
    EXPECT_NEAR(legs.x[i], kHome[i], 5.0 / 3600.0) << i;
  }
}

// A stop close to the edge of the valid band (4055) is found like any other: the leg still
// gets far enough behind its target there to be seen pushing.
TEST(CalibrationRoutine, FindsAStopNextToTheEdgeOfTheValidBand) {
  CalibrationRoutine r;
  Legs legs;
  legs.extended_code[2] = 4045.0;
  legs.retracted_code[4] = 50.0;
  r.start(kHome);
  run(r, legs);
  ASSERT_EQ(r.phase(), CalPhase::passed) << to_string(r.reason());
  EXPECT_NEAR(r.extended_code(2), 4045.0, 1.0);
  EXPECT_NEAR(r.retracted_code(4), 50.0, 1.0);
}

TEST(CalibrationRoutine, NamesEachBadLegAndAppliesNothing) {
  CalibrationRoutine r;
  Legs legs;
  legs.sign[1] = -1;      // motor wires swapped
  legs.dead[2] = true;    // no motion
  legs.stop_at[4] = 0.8;  // jammed at 80 % of the stroke
  r.start(kHome);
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
  r.start(kHome);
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
  // The others wait for it (it never catches up with its target), so they may fail with it.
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
  r.start(kHome);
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
  r.start(kHome);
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
  r.start(kHome);
  run(r, legs);
  ASSERT_EQ(r.phase(), CalPhase::passed);
  r.mark(CalReason::storage_failed);
  EXPECT_EQ(r.phase(), CalPhase::passed);
  EXPECT_EQ(r.reason(), CalReason::storage_failed);
  r.mark(CalReason::inconsistent);
  EXPECT_EQ(r.phase(), CalPhase::failed);
  // A new run starts clean.
  r.start(kHome);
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
