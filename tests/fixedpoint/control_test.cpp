// The control blocks: clamp and rate_limit exhaustively over small formats; the PI block
// for its anti-windup, recovery, bumpless reset, and equality with a rational model that
// rounds at the same points.
#include <fixedpoint/control.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "check_count.hpp"
#include "reference.hpp"

namespace {

using fx::fixed;
using fx::ufixed;

TEST(Clamp, EveryValueEveryBand) {
  using T = fixed<8, 4>;
  for (std::int64_t lo = T::min_raw; lo <= T::max_raw; lo += 7) {
    for (std::int64_t hi = T::min_raw; hi <= T::max_raw; hi += 5) {
      for (std::int64_t x = T::min_raw; x <= T::max_raw; ++x) {
        const std::int64_t want = lo > hi ? lo : (x < lo ? lo : (x > hi ? hi : x));
        FX_CHECK_EQ(fx::clamp(T::from_raw(x), T::from_raw(lo), T::from_raw(hi)).raw(), want,
                    "clamp " + std::to_string(x) + " to [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
      }
    }
  }
}

TEST(RateLimit, EveryTargetEveryPrevious) {
  using T = fixed<8, 4, fx::q_mode::trn, fx::o_mode::sat>;
  using Step = ufixed<6, 2>;  // same LSB as T
  for (std::int64_t step : {0, 1, 3, 16, 63}) {
    for (std::int64_t prev = T::min_raw; prev <= T::max_raw; ++prev) {
      for (std::int64_t target = T::min_raw; target <= T::max_raw; ++target) {
        const std::int64_t want = target > prev + step ? prev + step : (target < prev - step ? prev - step : target);
        FX_CHECK_EQ(fx::rate_limit(T::from_raw(target), T::from_raw(prev), Step::from_raw(step)).raw(), want,
                    "rate_limit step " + std::to_string(step) + " from " + std::to_string(prev) + " to " +
                        std::to_string(target));
      }
    }
  }
}

// An actuator-loop-sized PI: Q1.15 error and output, Q2.30 integrator, 16-bit gains.
using Err = fixed<16, 1, fx::q_mode::rnd_conv, fx::o_mode::sat>;
using Out = fixed<16, 1, fx::q_mode::rnd_conv, fx::o_mode::sat>;
using Integ = fixed<32, 2, fx::q_mode::trn, fx::o_mode::sat>;
using Kp = ufixed<16, 6>;
using Ki = ufixed<16, 0>;
using Kb = ufixed<16, 0>;
using PiClamp = fx::pi<Err, Out, Integ, Kp, Ki, fx::anti_windup::clamping, Kb>;
using PiBack = fx::pi<Err, Out, Integ, Kp, Ki, fx::anti_windup::back_calculation, Kb>;

template <class Pi>
typename Pi::gains make_gains(double kp, double ki, double kb, double limit) {
  return typename Pi::gains{fx::from_double<Kp>(kp), fx::from_double<Ki>(ki), fx::from_double<Kb>(kb),
                            fx::from_double<Out>(-limit), fx::from_double<Out>(limit)};
}

// Drives a PI with a constant error the "plant" never removes, then reverses the error and
// counts the steps until the output leaves saturation.
template <class Pi>
int steps_to_recover(const typename Pi::gains& g, double e_hold, double e_back, int hold_steps, double* integ_max) {
  typename Pi::state s{};
  *integ_max = 0.0;
  for (int k = 0; k < hold_steps; ++k) {
    Pi::step(g, s, fx::from_double<Err>(e_hold), Out{});
    *integ_max = std::fmax(*integ_max, s.integ.to_double());
  }
  for (int k = 0; k < 100000; ++k) {
    const auto out = Pi::step(g, s, fx::from_double<Err>(e_back), Out{});
    if (!out.saturated_high) return k;
  }
  return -1;
}

TEST(Pi, IntegratorBoundedAndFastRecoveryWithBothAntiWindups) {
  constexpr double kp = 2.5, ki = 0.001, kb = 0.1, limit = 0.9, e = 0.1;
  // Naive PI, same numbers in double: the integrator runs to Integ's limit (2.0) and the
  // output stays saturated until ki*e has paid it back.
  const double naive_recovery = (2.0 - kp * e - limit) / (ki * e);  // 8500 steps
  double integ_max = 0.0;
  const int clamp_steps = steps_to_recover<PiClamp>(make_gains<PiClamp>(kp, ki, kb, limit), e, -e, 200000, &integ_max);
  // Clamping holds the integrator where the output first saturated: limit - kp e = 0.65.
  FX_CHECK_EQ(integ_max <= limit - kp * e + 2 * ki * e, true, "clamping integrator max " + std::to_string(integ_max));
  FX_CHECK_EQ(clamp_steps >= 0 && clamp_steps <= 1, true, "clamping recovery " + std::to_string(clamp_steps));
  const int back_steps = steps_to_recover<PiBack>(make_gains<PiBack>(kp, ki, kb, limit), e, -e, 200000, &integ_max);
  // Back-calculation settles where ki e balances kb (u_sat - u): limit - kp e + ki e / kb.
  FX_CHECK_EQ(integ_max <= limit - kp * e + ki * e / kb + 1e-4, true,
              "back-calculation integrator max " + std::to_string(integ_max));
  FX_CHECK_EQ(back_steps >= 0 && back_steps <= 1, true, "back-calculation recovery " + std::to_string(back_steps));
  EXPECT_GT(naive_recovery, 100.0 * (clamp_steps + back_steps + 1));
}

TEST(Pi, SaturationFlagsAndLimits) {
  const auto g = make_gains<PiClamp>(4.0, 0.01, 0.0, 0.5);
  PiClamp::state s{};
  const auto high = PiClamp::step(g, s, fx::from_double<Err>(0.5), Out{});
  EXPECT_TRUE(high.saturated_high);
  EXPECT_FALSE(high.saturated_low);
  EXPECT_EQ(high.u, g.out_max);
  EXPECT_EQ(s.integ.raw(), 0) << "a saturating error must not wind the integrator";
  const auto low = PiClamp::step(g, s, fx::from_double<Err>(-0.5), Out{});
  EXPECT_TRUE(low.saturated_low);
  EXPECT_EQ(low.u, g.out_min);
  const auto mid = PiClamp::step(g, s, fx::from_double<Err>(0.01), Out{});
  EXPECT_FALSE(mid.saturated_high || mid.saturated_low);
}

// A band that moves per step (slew limit, stroke end) bounds the output and stops the
// integration like the fixed limits, but never squeezes the integrator into the band: the
// integrator keeps its value when the band is narrow and kp * e carries the output.
TEST(Pi, MovingBandBoundsOutputWithoutSqueezingIntegrator) {
  const auto g = make_gains<PiClamp>(4.0, 0.01, 0.0, 0.9);
  PiClamp::state s{fx::from_double<Integ>(0.1)};
  const Out lo = fx::from_double<Out>(0.50);
  const Out hi = fx::from_double<Out>(0.55);
  // kp e = 0.8: the unclamped output 0.9 is above the band.
  const auto a = PiClamp::step(g, s, fx::from_double<Err>(0.2), Out{}, lo, hi);
  EXPECT_EQ(a.u, hi);
  EXPECT_TRUE(a.saturated_high);
  EXPECT_EQ(s.integ, fx::from_double<Integ>(0.1)) << "winding into the band's top: held";
  // A small error inside the band: output in the band, integrator integrates from 0.1 (a
  // squeeze would have moved it to 0.5 first).
  PiClamp::state t{fx::from_double<Integ>(0.1)};
  const auto b = PiClamp::step(g, t, fx::from_double<Err>(0.1), Out{}, lo, hi);
  EXPECT_GE(b.u, lo);  // 0.4 + 0.1 = 0.5 (to rounding)
  EXPECT_LE(b.u, hi);
  EXPECT_NEAR(t.integ.to_double(), 0.1 + 0.01 * 0.1, 1e-4);
  // Below the band with a positive error: integrating is not winding (it raises u).
  PiClamp::state w{fx::from_double<Integ>(0.0)};
  const auto c = PiClamp::step(g, w, fx::from_double<Err>(0.05), Out{}, lo, hi);
  EXPECT_EQ(c.u, lo);
  EXPECT_TRUE(c.saturated_low);
  EXPECT_GT(w.integ.raw(), 0);
  // The two-argument step is the band [out_min, out_max].
  PiClamp::state x{}, y{};
  for (double e : {0.3, -0.3, 0.01, -0.2, 0.05}) {
    const auto u1 = PiClamp::step(g, x, fx::from_double<Err>(e), Out{});
    const auto u2 = PiClamp::step(g, y, fx::from_double<Err>(e), Out{}, g.out_min, g.out_max);
    EXPECT_EQ(u1.u, u2.u);
    EXPECT_EQ(x.integ, y.integ);
  }
}

// Bumpless reset: after reset the next step, with the same error and feed-forward, gives
// the requested output exactly (Integ is finer than kp * e and ff here).
template <class Pi>
void check_bumpless(const typename Pi::gains& g) {
  std::uint32_t seed = 12345U;
  const auto rnd = [&seed](std::int64_t span) {
    seed = seed * 1664525U + 1013904223U;
    return static_cast<std::int64_t>(seed >> 8) % (2 * span + 1) - span;
  };
  for (int trial = 0; trial < 20000; ++trial) {
    typename Pi::state s{Integ::from_raw(rnd(1 << 30))};
    const Err e = Err::from_raw(rnd(2000));
    const Out ff = Out::from_raw(rnd(4000));
    const Out u_now = Out::from_raw(rnd(20000));
    Pi::reset(g, s, e, ff, u_now);
    const auto out = Pi::step(g, s, e, ff);
    FX_CHECK_EQ(out.u.raw(), u_now.raw(), "bumpless reset trial " + std::to_string(trial));
  }
}

TEST(Pi, BumplessReset) {
  check_bumpless<PiClamp>(make_gains<PiClamp>(2.5, 0.01, 0.1, 0.9));
  check_bumpless<PiBack>(make_gains<PiBack>(2.5, 0.01, 0.1, 0.9));
}

// The rational model: the same PI on integers of the reference grid (2^-48), rounding with
// the reference model at the points where the library converts.
constexpr int kGrid = 48;
std::int64_t on_grid(std::int64_t raw, int frac_bits) { return raw * ref::ipow2(kGrid - frac_bits); }

struct RationalPi {
  std::int64_t kp, ki, kb, lo, hi;  // raw values in Kp / Ki / Kb / Out formats
  bool back_calculation;
  std::int64_t integ = 0;  // raw Integ

  std::int64_t step(std::int64_t e, std::int64_t ff) {  // raw Err and Out -> raw Out
    constexpr ref::format out_f = ref::format_of<Out>();
    constexpr ref::format integ_f = ref::format_of<Integ>();
    const std::int64_t u_unsat =
        on_grid(kp * e, Kp::fwidth + Err::fwidth) + on_grid(integ, Integ::fwidth) + on_grid(ff, Out::fwidth);
    const bool high = u_unsat > on_grid(hi, Out::fwidth);
    const bool low = u_unsat < on_grid(lo, Out::fwidth);
    const std::int64_t u = high ? hi : (low ? lo : ref::assign(u_unsat, out_f, kGrid));
    const std::int64_t inc = on_grid(ki * e, Ki::fwidth + Err::fwidth);
    if (!back_calculation) {
      if (!((high && e > 0) || (low && e < 0))) {
        std::int64_t i = ref::assign(on_grid(integ, Integ::fwidth) + inc, integ_f, kGrid);
        const std::int64_t ilo = lo * ref::ipow2(Integ::fwidth - Out::fwidth);
        const std::int64_t ihi = hi * ref::ipow2(Integ::fwidth - Out::fwidth);
        integ = i < ilo ? ilo : (i > ihi ? ihi : i);
      }
    } else {
      const std::int64_t excess = ref::assign(on_grid(u, Out::fwidth) - u_unsat, integ_f, kGrid);
      // kb * excess has 46 fractional bits: still on the 48-bit grid.
      integ = ref::assign(on_grid(integ, Integ::fwidth) + inc + on_grid(kb * excess, Kb::fwidth + Integ::fwidth),
                          integ_f, kGrid);
    }
    return u;
  }
};

template <class Pi>
void check_against_rational(bool back_calculation) {
  const auto g = make_gains<Pi>(3.7, 0.0123, 0.07, 0.8);
  typename Pi::state s{};
  RationalPi model{g.kp.raw(), g.ki.raw(), g.kb.raw(), g.out_min.raw(), g.out_max.raw(), back_calculation};
  std::uint32_t seed = 99U;
  std::int64_t e_raw = 0;
  for (int k = 0; k < 200000; ++k) {
    seed = seed * 1664525U + 1013904223U;
    // A random walk that visits both saturations, and occasional large jumps.
    e_raw += static_cast<std::int64_t>(seed >> 20) - 2048;
    if ((seed & 0xFFU) == 0U) e_raw = -e_raw;
    e_raw = e_raw > Err::max_raw ? Err::max_raw : (e_raw < Err::min_raw ? Err::min_raw : e_raw);
    const std::int64_t ff_raw = static_cast<std::int64_t>((seed >> 4) & 0x7FFU) - 1024;
    const auto out = Pi::step(g, s, Err::from_raw(e_raw), Out::from_raw(ff_raw));
    const std::int64_t want = model.step(e_raw, ff_raw);
    FX_CHECK_EQ(out.u.raw(), want, "PI output at step " + std::to_string(k));
    FX_CHECK_EQ(s.integ.raw(), model.integ, "PI integrator at step " + std::to_string(k));
  }
}

TEST(Pi, EqualsRationalModelClamping) { check_against_rational<PiClamp>(false); }
TEST(Pi, EqualsRationalModelBackCalculation) { check_against_rational<PiBack>(true); }

}  // namespace
