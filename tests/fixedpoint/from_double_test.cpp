// fx::from_double: every representable value and every tie of several formats with both
// neighbours of each tie (one double ULP either side), signed zeros, subnormals, infinities,
// NaNs and huge values, in all 7 x 4 modes. The reference decomposes the double with
// std::frexp and rounds the exact rational with the reference model.
#include <fixedpoint/fixed.hpp>
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <limits>
#include <string>

#include "check_count.hpp"
#include "reference.hpp"

namespace {

using fx::fixed;
using fx::ufixed;

// The raw value format f must take for x: finite x, decomposed as M * 2^e with M a 53-bit
// integer. Values too small for the rational (far below half an LSB) and too large for it
// (far beyond the range) are handled by what the value must round or overflow to.
std::int64_t expected_raw(double x, const ref::format& f) {
  const std::int64_t hi = f.s ? ref::ipow2(f.w - 1) - 1 : ref::ipow2(f.w) - 1;
  const std::int64_t lo = f.s ? -ref::ipow2(f.w - 1) : 0;
  if (x == 0.0) return 0;
  int exp2 = 0;
  const double mant = std::frexp(x, &exp2);  // x = mant * 2^exp2, 0.5 <= |mant| < 1
  const auto m = static_cast<std::int64_t>(std::ldexp(mant, 53));
  const int shift = exp2 - 53 + (f.w - f.i);  // x in destination LSBs = m * 2^shift
  if (shift >= 0) {
    if (shift + 54 > 62) {
      // Far beyond any tested range: saturate, zero, or wrap (m * 2^shift has no low bits
      // when shift >= W).
      switch (f.o) {
        case fx::o_mode::sat: return x > 0 ? hi : lo;
        case fx::o_mode::sat_sym: return x > 0 ? hi : (f.s ? -hi : 0);
        case fx::o_mode::sat_zero: return 0;
        case fx::o_mode::wrap: {
          if (shift >= f.w) return 0;
          return ref::round_and_fit((m % ref::ipow2(f.w - shift)) * ref::ipow2(shift), 1, f);
        }
      }
    }
    return ref::round_and_fit(m * ref::ipow2(shift), 1, f);
  }
  if (-shift > 61) {
    // |x| < 2^54 / 2^62 LSB: strictly between 0 and half an LSB, never a tie.
    const bool neg = x < 0;
    std::int64_t v = 0;
    if (neg && f.q == fx::q_mode::trn) v = -1;
    return ref::round_and_fit(v, 1, f);
  }
  return ref::round_and_fit(m, ref::ipow2(-shift), f);
}

template <int W, int I, bool S>
struct EveryValueAndTie {
  template <fx::q_mode Q, fx::o_mode O>
  void operator()() const {
    using T = fx::basic_fixed<W, I, S, Q, O>;
    constexpr ref::format f{W, I, S, Q, O};
    const double lsb = std::ldexp(1.0, I - W);
    const auto run = [&](double x) {
      FX_CHECK_EQ(fx::from_double<T>(x).raw(), expected_raw(x, f),
                  ref::describe(f) + " from_double " + std::to_string(x));
    };
    // The whole range plus a margin of out-of-range values on both sides.
    const std::int64_t margin = 40;
    for (std::int64_t k = T::min_raw - margin; k <= T::max_raw + margin; ++k) {
      const double exact = static_cast<double>(k) * lsb;
      const double tie = (static_cast<double>(k) + 0.5) * lsb;
      run(exact);
      run(tie);
      run(std::nextafter(tie, HUGE_VAL));
      run(std::nextafter(tie, -HUGE_VAL));
      run(std::nextafter(exact, HUGE_VAL));
      run(std::nextafter(exact, -HUGE_VAL));
    }
    // Signed zeros, subnormals, the smallest normal, huge values.
    const double specials[] = {0.0,
                               -0.0,
                               std::numeric_limits<double>::denorm_min(),
                               -std::numeric_limits<double>::denorm_min(),
                               3 * std::numeric_limits<double>::denorm_min(),
                               DBL_MIN,
                               -DBL_MIN,
                               DBL_MIN / 3,
                               -DBL_MIN / 3,
                               1e300,
                               -1e300,
                               DBL_MAX,
                               -DBL_MAX,
                               std::ldexp(1.0, 60),
                               -std::ldexp(1.0, 60),
                               std::ldexp(1.0, 60) + std::ldexp(1.0, 10),
                               std::ldexp(3.0, I - W + 2),
                               -std::ldexp(5.0, I - W + 4)};
    for (double x : specials) run(x);
    // Non-finite values: NaN is 0, infinities are the largest and smallest value.
    const std::int64_t lowest = (S && O == fx::o_mode::sat_sym) ? -T::max_raw : T::min_raw;
    FX_CHECK_EQ(fx::from_double<T>(std::numeric_limits<double>::quiet_NaN()).raw(), 0, "NaN");
    FX_CHECK_EQ(fx::from_double<T>(-std::numeric_limits<double>::quiet_NaN()).raw(), 0, "-NaN");
    FX_CHECK_EQ(fx::from_double<T>(std::numeric_limits<double>::signaling_NaN()).raw(), 0, "sNaN");
    FX_CHECK_EQ(fx::from_double<T>(HUGE_VAL).raw(), T::max_raw, "+inf");
    FX_CHECK_EQ(fx::from_double<T>(-HUGE_VAL).raw(), lowest, "-inf");
  }
};

TEST(FromDouble, EveryValueAndTieSigned) {
  ref::for_all_modes(EveryValueAndTie<8, 4, true>{});
  ref::for_all_modes(EveryValueAndTie<16, 8, true>{});
  ref::for_all_modes(EveryValueAndTie<1, 1, true>{});
}
TEST(FromDouble, EveryValueAndTieUnsigned) {
  ref::for_all_modes(EveryValueAndTie<8, 2, false>{});
  ref::for_all_modes(EveryValueAndTie<12, 12, false>{});
}
TEST(FromDouble, EveryValueAndTieOddIntegerWidths) {
  ref::for_all_modes(EveryValueAndTie<6, -2, true>{});
  ref::for_all_modes(EveryValueAndTie<5, 7, true>{});
  ref::for_all_modes(EveryValueAndTie<10, -20, false>{});
}

// A stored 32-bit format, for the values a firmware parameter conversion sees.
TEST(FromDouble, Q16_16Samples) {
  using T = fixed<32, 16, fx::q_mode::rnd_conv, fx::o_mode::sat>;
  FX_CHECK_EQ(fx::from_double<T>(0.1).raw(), 6554, "0.1");
  FX_CHECK_EQ(fx::from_double<T>(-0.1).raw(), -6554, "-0.1");
  FX_CHECK_EQ(fx::from_double<T>(32767.99999).raw(), T::max_raw, "just below the top");
  FX_CHECK_EQ(fx::from_double<T>(-32768.0).raw(), T::min_raw, "bottom");
  FX_CHECK_EQ(fx::from_double<T>(1.5 / 65536).raw(), 2, "tie to even up");
  FX_CHECK_EQ(fx::from_double<T>(2.5 / 65536).raw(), 2, "tie to even down");
  FX_CHECK_EQ(fx::from_double<T>(std::ldexp(1.0, 52) + 1).raw(), T::max_raw, "huge saturates");
}

}  // namespace
