// Behaviour of the fast loop: each stage's property, every fault path, and no heap.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "fastloop/fast_loop.hpp"
#include "support/alloc_guard.hpp"

namespace stewart::fastloop {
namespace {

constexpr const FastConfig& c = kFastConfig;
constexpr double kStroke = params::kFastLoop.stroke_m;

// The ADC code a leg at stroke x reads with the nominal calibration (inverse of calibrate).
std::uint16_t code_for(int ch, double x_m) {
  return static_cast<std::uint16_t>(std::lround(c.cal.offset[ch].to_double() + x_m / c.cal.gain[ch].to_double()));
}

FastInputs inputs_at(double x_m, bool run) {
  FastInputs in{};
  for (int i = 0; i < kChannels; ++i) in.adc_code[i] = code_for(i, x_m);
  in.run = run;
  return in;
}

Setpoint setpoint_at(double target_m, double rate_m_s = 0.0, double duty_ff = 0.0) {
  Setpoint sp{};
  for (int i = 0; i < kChannels; ++i) {
    sp.target[i] = fx::from_double<Position>(target_m);
    sp.rate[i] = fx::from_double<Velocity>(rate_m_s);
    sp.duty_ff[i] = fx::from_double<Duty>(duty_ff);
  }
  return sp;
}

// A leg that integrates the duty (36 mm/s at full duty), enough to close the loop.
struct Legs {
  double x_m[kChannels];
  explicit Legs(double x) {
    for (double& v : x_m) v = x;
  }
  void fill(FastInputs& in) const {
    for (int i = 0; i < kChannels; ++i) in.adc_code[i] = code_for(i, x_m[i]);
  }
  void apply(const FastOutputs& o) {
    for (int i = 0; i < kChannels; ++i) {
      x_m[i] = std::fmin(kStroke, std::fmax(0.0, x_m[i] + o.duty[i].to_double() * 0.036e-3));
    }
  }
};

// Runs ticks in closed loop, posting `sp` every tenth tick; returns the last outputs.
FastOutputs run_closed(FastState& s, Legs& legs, const Setpoint& sp, int ticks, int first_tick = 0) {
  FastOutputs o{};
  for (int k = first_tick; k < first_tick + ticks; ++k) {
    FastInputs in{};
    legs.fill(in);
    in.run = true;
    in.has_setpoint = k % kInterpolationTicks == 0;
    in.setpoint = sp;
    o = fast_step(c, s, in);
    legs.apply(o);
  }
  return o;
}

TEST(FastLoopConfig, ParametersConvertedExactlyEnough) {
  // Every gain within half an LSB of its parameter (rounded, not truncated or saturated).
  const params::FastLoop& p = params::kFastLoop;
  EXPECT_NEAR(c.kp.to_double(), p.kp_duty_per_m, Kp::epsilon().to_double() / 2);
  EXPECT_NEAR(c.ki.to_double(), p.ki_duty_per_m_s / p.tick_hz, Ki::epsilon().to_double() / 2);
  EXPECT_NEAR(c.kv.to_double(), p.kv_duty_per_m_s, Kv::epsilon().to_double() / 2);
  EXPECT_NEAR(c.duty_slew.to_double(), p.duty_slew_per_s / p.tick_hz, Duty::epsilon().to_double() / 2);
  EXPECT_NEAR(c.position_alpha.to_double(), 1.0 - std::exp(-2.0 * M_PI * p.position_filter_hz / p.tick_hz),
              FilterCoef::epsilon().to_double() / 2 + 1e-12);
  EXPECT_NEAR(c.velocity_alpha.to_double(), 1.0 - std::exp(-2.0 * M_PI * p.velocity_filter_hz / p.tick_hz),
              FilterCoef::epsilon().to_double() / 2 + 1e-12);
  EXPECT_EQ(c.weight[0].to_double(), 1.0);
  EXPECT_EQ(c.weight[kInterpolationTicks].to_double(), 0.0);
  for (int i = 0; i < kChannels; ++i) {
    const double gain = p.stroke_m / (p.adc_code_extended[i] - p.adc_code_retracted[i]);
    EXPECT_NEAR(c.cal.gain[i].to_double(), gain, CalGain::epsilon().to_double() / 2);
    // The calibrated ends land on the stroke's ends within one gain LSB times the code.
    EXPECT_NEAR(
        calibrate(static_cast<std::uint16_t>(p.adc_code_extended[i]), c.cal.offset[i], c.cal.gain[i]).to_double(),
        p.stroke_m, 4096 * CalGain::epsilon().to_double());
    EXPECT_EQ(calibrate(static_cast<std::uint16_t>(p.adc_code_retracted[i]), c.cal.offset[i], c.cal.gain[i]).raw(), 0);
  }
}

// The hold band: a setpoint at rest reached within hold_enter gets zero duty (the
// self-locking screw holds the leg; no proportional term, no integration) while the
// position stays within hold_leave, whatever it reads in between; beyond hold_leave, or
// with any rate in the setpoint, the PI runs again from the frozen integrator.
TEST(FastLoop, HoldsAtRestInsideTheBandAndLeavesBeyondIt) {
  const double lsb = c.cal.gain[0].to_double();  // one code of stroke, ~49 um
  ASSERT_LT(lsb, c.hold_leave.to_double());      // a code of noise stays inside the band
  FastState s = initial_fast_state();
  Legs legs(0.1);
  FastInputs in{};
  legs.fill(in);
  fast_step(c, s, in);
  // Closed loop onto a target half a millimetre away: it moves, then holds.
  FastOutputs o = run_closed(s, legs, setpoint_at(0.1005), 2000);
  ASSERT_EQ(o.holding, 0x3F);
  const Integ integ = s.ch[0].pi.integ;
  const Duty held = o.duty[0];
  EXPECT_EQ(held.raw(), 0);
  // The reading dithers by a code either way: the duty and the integrator do not move.
  for (int k = 0; k < 200; ++k) {
    in = FastInputs{};
    for (int i = 0; i < kChannels; ++i)
      in.adc_code[i] = static_cast<std::uint16_t>(code_for(i, legs.x_m[i]) + (k % 3) - 1);
    in.run = true;
    in.has_setpoint = k % kInterpolationTicks == 0;
    in.setpoint = setpoint_at(0.1005);
    o = fast_step(c, s, in);
    ASSERT_EQ(o.holding, 0x3F) << k;
    ASSERT_EQ(o.duty[0].raw(), held.raw()) << k;
    ASSERT_EQ(s.ch[0].pi.integ.raw(), integ.raw()) << k;
  }
  // Any rate in the setpoint ends the hold at once.
  in.has_setpoint = true;
  in.setpoint = setpoint_at(0.1005, 1e-6);
  legs.fill(in);
  o = fast_step(c, s, in);
  EXPECT_EQ(o.holding, 0);
  // Back at rest, then pushed 0.2 mm off (beyond hold_leave): the PI drives it back.
  run_closed(s, legs, setpoint_at(0.1005), 1000);
  for (double& x : legs.x_m) x += 2.0 * c.hold_leave.to_double();
  for (int k = 0; k < 40; ++k) {
    in = FastInputs{};
    legs.fill(in);
    in.run = true;
    in.has_setpoint = k % kInterpolationTicks == 0;
    in.setpoint = setpoint_at(0.1005);
    o = fast_step(c, s, in);
  }
  EXPECT_EQ(o.holding, 0);
  EXPECT_LT(o.duty[0].raw(), held.raw());  // pulling back in
  o = run_closed(s, legs, setpoint_at(0.1005), 2000);
  EXPECT_EQ(o.holding, 0x3F);
  // Held where it entered the band: with zero duty this test's leg (a pure integrator of
  // the duty) stays put, within hold_enter as the pot reads it.
  EXPECT_NEAR(legs.x_m[0], 0.1005, c.hold_enter.to_double() + c.cal.gain[0].to_double());
}

TEST(FastLoop, PrimesOnFirstValidCodeAndIdlesWithZeroDuty) {
  FastState s = initial_fast_state();
  const FastOutputs o = fast_step(c, s, inputs_at(0.1, false));
  EXPECT_EQ(o.primed, 0x3F);
  for (int i = 0; i < kChannels; ++i) {
    EXPECT_EQ(o.duty[i].raw(), 0);
    EXPECT_NEAR(o.position[i].to_double(), 0.1, 0.6 * c.cal.gain[i].to_double());
    EXPECT_EQ(o.velocity[i].raw(), 0);
    EXPECT_EQ(o.reference[i].raw(), o.position[i].raw());  // idle: the reference follows
  }
  EXPECT_FALSE(o.fault());
}

TEST(FastLoop, InterpolationIsExactAtBothEndsAndMonotonic) {
  FastState s = initial_fast_state();
  fast_step(c, s, inputs_at(0.1, false));
  FastInputs in = inputs_at(0.1, true);
  const Position from = s.ch[0].reference;
  in.has_setpoint = true;
  in.setpoint = setpoint_at(0.11);
  Position prev = from;
  for (int k = 1; k <= 2 * kInterpolationTicks; ++k) {
    const FastOutputs o = fast_step(c, s, in);
    in.has_setpoint = false;
    const Position r = o.reference[0];
    if (k < kInterpolationTicks) {
      EXPECT_GT(r, prev) << k;
      EXPECT_LT(r, in.setpoint.target[0]) << k;
      // k tenths of the way, within one LSB.
      const double want = from.to_double() + (0.11 - from.to_double()) * k / kInterpolationTicks;
      EXPECT_NEAR(r.to_double(), want, 2 * Position::epsilon().to_double() + 1e-5 * 0.01) << k;
    } else {
      EXPECT_EQ(r.raw(), in.setpoint.target[0].raw()) << k;  // then held, bit for bit
    }
    prev = r;
  }
}

TEST(FastLoop, StepIsTrackedIntoTheHoldBand) {
  FastState s = initial_fast_state();
  Legs legs(0.1);
  FastInputs in{};
  legs.fill(in);
  fast_step(c, s, in);
  // 8 mm in one slow period: more than the slow loop ever asks (a leg moves 0.36 mm per
  // period at full duty), less than the tracking watchdog's 10 mm.
  const FastOutputs o = run_closed(s, legs, setpoint_at(0.108), 3000);
  EXPECT_EQ(o.holding, 0x3F);
  for (int i = 0; i < kChannels; ++i) {
    // At rest on the target: inside the hold band, and the leg within one more ADC code of
    // it (the loop cannot see finer).
    EXPECT_NEAR(o.position[i].to_double(), 0.108, c.hold_leave.to_double()) << i;
    EXPECT_NEAR(legs.x_m[i], 0.108, c.hold_leave.to_double() + 1.5 * c.cal.gain[i].to_double()) << i;
  }
  EXPECT_FALSE(o.fault());
}

TEST(FastLoop, DutyNeverExceedsLimitOrSlew) {
  // 100 mm jumps keep the duty saturated for seconds; the tracking watchdog (which would
  // stop it, legitimately, with a jump to zero) is off for this test.
  FastConfig cfg = c;
  cfg.tracking_ticks = 0xFFFF;
  FastState s = initial_fast_state();
  Legs legs(0.05);
  FastInputs in{};
  legs.fill(in);
  Duty prev[kChannels] = {};
  fast_step(cfg, s, in);
  for (int k = 0; k < 2000; ++k) {
    in = FastInputs{};
    legs.fill(in);
    in.run = true;
    in.has_setpoint = k % kInterpolationTicks == 0;
    in.setpoint = setpoint_at(k < 1000 ? 0.15 : 0.05);  // 100 mm jumps: saturation
    const FastOutputs o = fast_step(cfg, s, in);
    EXPECT_FALSE(o.fault());
    for (int i = 0; i < kChannels; ++i) {
      EXPECT_LE(std::abs(o.duty[i].raw()), c.duty_limit.raw());
      EXPECT_LE(std::abs(o.duty[i].raw() - prev[i].raw()), c.duty_slew.raw()) << k;
      prev[i] = o.duty[i];
    }
    legs.apply(o);
  }
}

TEST(FastLoop, AntiWindupRecoversWithinTicksAfterLongSaturation) {
  // A leg held against the target for 5 s: with windup the integrator would carry seconds
  // of error; with clamping it is bounded by the duty limit and the duty reverses as soon
  // as the error does.
  FastState s = initial_fast_state();
  FastInputs in = inputs_at(0.1, false);
  fast_step(c, s, in);
  in.run = true;
  for (int k = 0; k < 5000; ++k) {  // the leg does not move: saturated at +duty_limit
    in.has_setpoint = k % kInterpolationTicks == 0;
    in.setpoint = setpoint_at(0.15);
    fast_step(c, s, in);
  }
  EXPECT_LE(s.ch[0].pi.integ, c.duty_limit);
  EXPECT_EQ(s.tracking, 0x3F);  // and the watchdog said so
  clear_fast_faults(s);
  // Now the target falls 1 mm below the leg: duty must turn negative within the slew time
  // from the limit (19 ticks), not after the integrator unwinds.
  int ticks_to_reverse = -1;
  for (int k = 0; k < 200 && ticks_to_reverse < 0; ++k) {
    in.has_setpoint = k % kInterpolationTicks == 0;
    in.setpoint = setpoint_at(0.099);
    const FastOutputs o = fast_step(c, s, in);
    if (o.duty[0].raw() < 0) ticks_to_reverse = k;
  }
  const int slew_ticks = static_cast<int>(c.duty_limit.raw() / c.duty_slew.raw()) + 1;
  EXPECT_GE(ticks_to_reverse, 0);
  EXPECT_LE(ticks_to_reverse, slew_ticks + kInterpolationTicks);
}

// Runs `ticks` with the legs starting at x and a setpoint that pushes outwards (targets
// beyond the stroke and a duty feed-forward pushing the same way); checks every tick that
// no duty pushes outwards while a leg is beyond a soft limit. Returns the soft_limited bits
// seen.
std::uint8_t push_against_end(double x_m, double target_m, double duty_ff, int ticks) {
  FastState s = initial_fast_state();
  Legs legs(x_m);
  FastInputs in{};
  legs.fill(in);
  fast_step(c, s, in);
  std::uint8_t seen = 0;
  for (int k = 0; k < ticks; ++k) {
    in = FastInputs{};
    legs.fill(in);
    in.run = true;
    in.has_setpoint = k % kInterpolationTicks == 0;
    in.setpoint = setpoint_at(target_m, 0.0, duty_ff);
    const FastOutputs o = fast_step(c, s, in);
    EXPECT_FALSE(o.fault());
    for (int i = 0; i < kChannels; ++i) {
      if (o.position[i] >= c.soft_max) {
        EXPECT_LE(o.duty[i].raw(), 0) << k;
      }
      if (o.position[i] <= c.soft_min) {
        EXPECT_GE(o.duty[i].raw(), 0) << k;
      }
      EXPECT_LE(o.reference[i], c.soft_max);
      EXPECT_GE(o.reference[i], c.soft_min);
    }
    seen |= o.soft_limited;
    legs.apply(o);
    for (int i = 0; i < kChannels; ++i) {
      // Never further out than where it started or the soft limit plus two codes and the
      // travel during the position filter's lag (the limit acts on the filtered position)
      // and one tick.
      const double lag_s = 1.0 / (2.0 * M_PI * params::kFastLoop.position_filter_hz) + 1e-3;
      const double slack = 2 * c.cal.gain[i].to_double() + 0.036 * lag_s;
      EXPECT_LE(legs.x_m[i], std::fmax(x_m, c.soft_max.to_double() + slack));
      EXPECT_GE(legs.x_m[i], std::fmin(x_m, c.soft_min.to_double() - slack));
    }
  }
  return seen;
}

TEST(FastLoop, SoftLimitsStopOutwardPushAtBothEnds) {
  EXPECT_EQ(push_against_end(kStroke - 0.0015, kStroke + 0.05, 0.5, 500), 0x3F);
  EXPECT_EQ(push_against_end(0.0015, -0.05, -0.5, 500), 0x3F);
  // From inside the band the legs stop at the limit.
  EXPECT_NE(push_against_end(kStroke - 0.01, kStroke + 0.05, 0.5, 1000), 0);
}

TEST(FastLoop, SoftLimitAllowsInwardAtOnce) {
  FastState s = initial_fast_state();
  Legs legs(kStroke - 0.0015);
  FastInputs in{};
  legs.fill(in);
  fast_step(c, s, in);
  const double start = legs.x_m[0];
  run_closed(s, legs, setpoint_at(kStroke - 0.005), 20);
  EXPECT_LT(legs.x_m[0], start - 1e-4);  // moving in within 20 ms
  run_closed(s, legs, setpoint_at(kStroke - 0.005), 2000, 20);
  for (int i = 0; i < kChannels; ++i) {
    EXPECT_NEAR(legs.x_m[i], kStroke - 0.005, 1.5 * c.cal.gain[i].to_double()) << i;
  }
}

TEST(FastLoop, OpenPotFaultsOnThirdInvalidTickWithDutiesZeroInThatTick) {
  for (const std::uint16_t bad : {std::uint16_t{0}, std::uint16_t{40}, std::uint16_t{4055}, std::uint16_t{4095},
                                  std::uint16_t{4096}, std::uint16_t{0xFFFF}}) {
    FastState s = initial_fast_state();
    Legs legs(0.1);
    FastInputs in{};
    legs.fill(in);
    fast_step(c, s, in);
    run_closed(s, legs, setpoint_at(0.13), 20);  // moving: nonzero duties
    for (int k = 1; k <= 3; ++k) {
      in = FastInputs{};
      legs.fill(in);
      in.run = true;
      in.adc_code[3] = bad;
      const FastOutputs o = fast_step(c, s, in);
      EXPECT_TRUE(o.invalid_code & (1U << 3));
      if (k < 3) {
        EXPECT_FALSE(o.fault()) << bad << " tick " << k;
        EXPECT_NE(o.duty[0].raw(), 0);
        // The filter holds the last good position.
        EXPECT_EQ(o.velocity[3].raw(), s.ch[3].velocity.raw());
      } else {
        EXPECT_EQ(o.open_pot, 1U << 3) << bad;
        for (int i = 0; i < kChannels; ++i) EXPECT_EQ(o.duty[i].raw(), 0) << i;
      }
    }
    // Latched: a good code does not clear it; clear_fast_faults does.
    in = FastInputs{};
    legs.fill(in);
    in.run = true;
    EXPECT_TRUE(fast_step(c, s, in).fault());
    clear_fast_faults(s);
    EXPECT_FALSE(fast_step(c, s, in).fault());
  }
}

TEST(FastLoop, TwoInvalidTicksAreNotAFault) {
  FastState s = initial_fast_state();
  FastInputs in = inputs_at(0.1, true);
  fast_step(c, s, in);
  for (int k = 0; k < 100; ++k) {
    in.adc_code[5] = (k % 3 == 2) ? code_for(5, 0.1) : 0;  // two bad, one good, repeated
    in.has_setpoint = k % kInterpolationTicks == 0;
    in.setpoint = setpoint_at(0.1);
    EXPECT_FALSE(fast_step(c, s, in).fault()) << k;
  }
}

TEST(FastLoop, TrackingFaultAfterTheConfiguredTicksOnlyOnTheStuckChannel) {
  FastState s = initial_fast_state();
  Legs legs(0.1);
  FastInputs in{};
  legs.fill(in);
  fast_step(c, s, in);
  run_closed(s, legs, setpoint_at(0.1), 100);
  int fault_tick = -1;
  for (int k = 0; k < 400 && fault_tick < 0; ++k) {
    in = FastInputs{};
    legs.fill(in);
    in.run = true;
    in.has_setpoint = k % kInterpolationTicks == 0;
    in.setpoint = setpoint_at(0.1);
    in.setpoint.target[2] = fx::from_double<Position>(0.13);  // leg 2 is stalled
    const FastOutputs o = fast_step(c, s, in);
    const double keep = legs.x_m[2];
    legs.apply(o);
    legs.x_m[2] = keep;
    if (o.tracking != 0U) {
      fault_tick = k;
      EXPECT_EQ(o.tracking, 1U << 2);
      for (int i = 0; i < kChannels; ++i) EXPECT_EQ(o.duty[i].raw(), 0);
    }
  }
  // The reference passes 10 mm of error at its 4th interpolation tick (30 mm over 10), then
  // tracking_ticks more.
  EXPECT_EQ(fault_tick, 3 + c.tracking_ticks - 1);
}

TEST(FastLoop, StallWithinTheErrorLimitIsATrackingFault) {
  // Leg 1 jammed 5 mm short of its target: inside the 10 mm limit, but the duty saturates
  // towards the target and the leg does not move.
  FastState s = initial_fast_state();
  Legs legs(0.1);
  FastInputs in{};
  legs.fill(in);
  fast_step(c, s, in);
  int fault_tick = -1;
  int pushing_from = -1;
  for (int k = 0; k < 600 && fault_tick < 0; ++k) {
    in = FastInputs{};
    legs.fill(in);
    in.run = true;
    in.has_setpoint = k % kInterpolationTicks == 0;
    in.setpoint = setpoint_at(0.1);
    in.setpoint.target[1] = fx::from_double<Position>(0.105);
    const FastOutputs o = fast_step(c, s, in);
    const double keep = legs.x_m[1];
    legs.apply(o);
    legs.x_m[1] = keep;
    if (pushing_from < 0 && o.duty[1] >= c.stall_duty) pushing_from = k;
    if (o.tracking != 0U) {
      fault_tick = k;
      EXPECT_EQ(o.tracking, 1U << 1);
    }
  }
  ASSERT_GE(pushing_from, 0);
  // tracking_ticks after the tick after the duty first reached stall_duty.
  EXPECT_EQ(fault_tick, pushing_from + c.tracking_ticks + 1);
}

TEST(FastLoop, AFreeLegAtFullDutyIsNotAStall) {
  FastConfig cfg = c;
  FastState s = initial_fast_state();
  Legs legs(0.02);
  FastInputs in{};
  legs.fill(in);
  fast_step(cfg, s, in);
  // 8 mm ahead every period: the duty saturates and the leg runs at full speed.
  for (int k = 0; k < 4000; ++k) {
    in = FastInputs{};
    legs.fill(in);
    in.run = true;
    in.has_setpoint = k % kInterpolationTicks == 0;
    in.setpoint = setpoint_at(std::fmin(0.18, legs.x_m[0] + 0.008));
    const FastOutputs o = fast_step(cfg, s, in);
    ASSERT_FALSE(o.fault()) << k;
    legs.apply(o);
  }
  EXPECT_GT(legs.x_m[0], 0.15);  // 4 s at 34 mm/s
}

TEST(FastLoop, StaleSetpointFaultsOnlyWhileRunning) {
  FastState s = initial_fast_state();
  FastInputs in = inputs_at(0.1, false);
  for (int k = 0; k < 500; ++k) EXPECT_FALSE(fast_step(c, s, in).fault());  // idle: fine
  in.run = true;
  in.has_setpoint = true;
  in.setpoint = setpoint_at(0.1);
  fast_step(c, s, in);
  in.has_setpoint = false;
  for (int k = 1; k <= c.stale_ticks; ++k) EXPECT_FALSE(fast_step(c, s, in).fault()) << k;
  const FastOutputs o = fast_step(c, s, in);
  EXPECT_TRUE(o.stale_setpoint);
  for (int i = 0; i < kChannels; ++i) EXPECT_EQ(o.duty[i].raw(), 0);
}

TEST(FastLoop, BumplessStartFromIdle) {
  // After idling anywhere, the first running tick's reference is where the leg is.
  FastState s = initial_fast_state();
  FastInputs in = inputs_at(0.07, false);
  for (int k = 0; k < 50; ++k) fast_step(c, s, in);
  in.run = true;
  const FastOutputs o = fast_step(c, s, in);
  for (int i = 0; i < kChannels; ++i) {
    EXPECT_EQ(o.reference[i].raw(), o.position[i].raw());
    EXPECT_EQ(o.duty[i].raw(), 0);
  }
}

// The firmware's entry point, with the fixed part compiled in and the tuning given, against
// the one that reads the whole configuration: every output and the whole state, tick by
// tick, through a closed-loop step, a setpoint that saturates the duty, soft limits, an open
// pot (fault) and idle ticks, with the nominal tuning, with a calibration that differs on
// every channel, and with every other tunable moved (gains, filters, soft limits, the
// tracking and stall thresholds).
TEST(FastLoop, BuiltInConfigurationStepsExactlyLikeTheRuntimeOne) {
  for (int variant = 0; variant < 3; ++variant) {
    params::FastLoop p = params::kFastLoop;
    if (variant >= 1) {
      for (int i = 0; i < kChannels; ++i) {
        p.adc_code_retracted[i] = 150 + 17 * i;
        p.adc_code_extended[i] = 3950 - 23 * i;
      }
    }
    if (variant == 2) {
      p.position_filter_hz = 35.0;
      p.velocity_filter_hz = 12.0;
      p.kp_duty_per_m = 650.0;
      p.ki_duty_per_m_s = 900.0;
      p.soft_limit_margin_m = 0.004;
      p.tracking_error_limit_m = 0.02;
      p.tracking_error_ticks = 120;
      p.stall_duty = 0.4;
      p.stall_travel_m = 0.001;
    }
    ASSERT_TRUE(fits(p));
    const FastConfig rc = make_fast_config(p);
    FastState a = initial_fast_state();
    FastState b = initial_fast_state();
    Legs legs(0.05);
    int ticks = 0;
    const auto same = [&](const FastOutputs& x, const FastOutputs& y) {
      for (int i = 0; i < kChannels; ++i) {
        ASSERT_EQ(x.duty[i].raw(), y.duty[i].raw()) << "tick " << ticks << " ch " << i;
        ASSERT_EQ(x.position[i].raw(), y.position[i].raw()) << ticks;
        ASSERT_EQ(x.velocity[i].raw(), y.velocity[i].raw()) << ticks;
        ASSERT_EQ(x.reference[i].raw(), y.reference[i].raw()) << ticks;
        ASSERT_EQ(a.ch[i].pi.integ.raw(), b.ch[i].pi.integ.raw()) << ticks;
        ASSERT_EQ(a.ch[i].stall_ticks, b.ch[i].stall_ticks) << ticks;
        ASSERT_EQ(a.ch[i].tracking_ticks, b.ch[i].tracking_ticks) << ticks;
      }
      ASSERT_EQ(x.invalid_code, y.invalid_code) << ticks;
      ASSERT_EQ(x.saturated, y.saturated) << ticks;
      ASSERT_EQ(x.soft_limited, y.soft_limited) << ticks;
      ASSERT_EQ(x.primed, y.primed) << ticks;
      ASSERT_EQ(x.fault(), y.fault()) << ticks;
    };
    const struct {
      double target_m;
      bool run;
      int ticks;
      bool open_pot;
    } phases[] = {{0.05, false, 30, false},  {0.09, true, 900, false}, {0.199, true, 600, false},
                  {0.001, true, 600, false}, {0.10, true, 200, true},  {0.10, false, 50, false}};
    for (const auto& ph : phases) {
      const Setpoint sp = setpoint_at(ph.target_m, 0.01, 0.2);
      for (int k = 0; k < ph.ticks; ++k, ++ticks) {
        FastInputs in{};
        legs.fill(in);
        if (ph.open_pot && k > 100) in.adc_code[2] = 0;
        in.run = ph.run;
        in.has_setpoint = k % kInterpolationTicks == 0;
        in.setpoint = sp;
        FastOutputs ox;
        FastOutputs oy;
        fast_step(rc, a, in, ox);
        b.tune = tuning_of(rc);
        fast_step_built_in(b, in.adc_code, in, oy);
        same(ox, oy);
        legs.apply(ox);
      }
    }
    EXPECT_TRUE(a.open_pot != 0U) << "the open-pot phase must have latched its fault";
  }
}

TEST(FastLoop, NoHeap) {
  test::AllocGuard guard;
  FastState s = initial_fast_state();
  Legs legs(0.1);
  FastInputs in{};
  legs.fill(in);
  fast_step(c, s, in);
  run_closed(s, legs, setpoint_at(0.12), 1000);
  clear_fast_faults(s);
  EXPECT_EQ(guard.count(), 0U);
}

}  // namespace
}  // namespace stewart::fastloop
