// fx::convert against the reference model: every source value, every one of the 7 x 4
// modes, for 24 (source, destination) format pairs that include narrowing, widening,
// signed to unsigned and back, negative I, I > W and one-bit formats.
#include <fixedpoint/fixed.hpp>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "check_count.hpp"
#include "reference.hpp"

namespace {

using fx::fixed;
using fx::ufixed;

template <class Src, int Wd, int Id, bool Sd>
struct ConvertEverySource {
  template <fx::q_mode Q, fx::o_mode O>
  void operator()() const {
    using Dst = fx::basic_fixed<Wd, Id, Sd, Q, O>;
    constexpr ref::format f{Wd, Id, Sd, Q, O};
    for (std::int64_t raw = Src::min_raw; raw <= Src::max_raw; ++raw) {
      const Dst y = fx::convert<Dst>(Src::from_raw(raw));
      const std::int64_t want = ref::assign(ref::scaled(raw, Src::width, Src::iwidth), f);
      FX_CHECK_EQ(y.raw(), want,
                  ref::describe(ref::format_of<Src>()) + " raw " + std::to_string(raw) + " -> " + ref::describe(f));
    }
  }
};

template <class Src, int Wd, int Id, bool Sd>
void convert_every_source() {
  ref::for_all_modes(ConvertEverySource<Src, Wd, Id, Sd>{});
}

TEST(Convert, NarrowingSigned) {
  convert_every_source<fixed<8, 4>, 4, 2, true>();
  convert_every_source<fixed<12, 3>, 6, 1, true>();
  convert_every_source<fixed<16, 8>, 8, 4, true>();
  convert_every_source<fixed<16, 1>, 9, 1, true>();
  convert_every_source<fixed<16, 16>, 8, 8, true>();
  convert_every_source<fixed<11, 5>, 3, 3, true>();
  convert_every_source<fixed<8, 0>, 2, 1, true>();
}

TEST(Convert, IdentityAndWidening) {
  convert_every_source<fixed<8, 4>, 8, 4, true>();
  convert_every_source<fixed<6, 6>, 10, 4, true>();
  convert_every_source<fixed<4, 2>, 12, 4, true>();
  convert_every_source<fixed<1, 1>, 4, 2, true>();
}

TEST(Convert, SignedToUnsignedAndBack) {
  convert_every_source<fixed<8, 4>, 6, 3, false>();
  convert_every_source<ufixed<8, 4>, 5, 2, true>();
  convert_every_source<ufixed<10, 10>, 4, 4, true>();
  convert_every_source<ufixed<16, 8>, 8, 8, false>();
  convert_every_source<ufixed<1, 0>, 3, 1, true>();
}

TEST(Convert, NegativeIntegerWidth) {
  convert_every_source<fixed<10, -2>, 6, -3, true>();
  convert_every_source<fixed<8, -4>, 8, 0, true>();
  convert_every_source<fixed<12, 6>, 4, -1, false>();
  convert_every_source<fixed<14, -3>, 5, -6, false>();
}

TEST(Convert, IntegerWidthAboveWidth) {
  convert_every_source<fixed<8, 12>, 6, 10, true>();
  convert_every_source<fixed<10, 4>, 4, 8, true>();
  convert_every_source<fixed<16, 4>, 12, 14, true>();
  convert_every_source<fixed<8, 4>, 1, 1, true>();
}

// Wide formats the exhaustive sweep cannot reach: the extremes of 32- and 64-bit values.
TEST(Convert, WideExtremes) {
  using S64 = fixed<64, 32>;
  using S32 = fixed<32, 16, fx::q_mode::rnd, fx::o_mode::sat>;
  using W32 = fixed<32, 16, fx::q_mode::rnd, fx::o_mode::wrap>;
  FX_CHECK_EQ(fx::convert<S32>(S64::lowest()).raw(), S32::min_raw, "64 -> 32 sat low");
  FX_CHECK_EQ(fx::convert<S32>(S64::highest()).raw(), S32::max_raw, "64 -> 32 sat high");
  // highest() of fixed<64,32> is 2^31 - 2^-32: it rounds to raw 2^47, whose low 32 bits
  // are zero.
  FX_CHECK_EQ(fx::convert<W32>(S64::highest()).raw(), 0, "64 -> 32 wrap after the carry");
  FX_CHECK_EQ(fx::convert<S64>(S32::lowest()).raw(), -(std::int64_t{1} << 47), "32 -> 64 exact");
  using U63 = ufixed<63, 63, fx::q_mode::trn, fx::o_mode::sat>;
  FX_CHECK_EQ(fx::convert<U63>(S64::lowest()).raw(), 0, "negative into unsigned saturates to 0");
  FX_CHECK_EQ(fx::convert<U63>(S64::highest()).raw(), 2147483647, "floor of 2^31 - eps");
  // A shift far beyond 64 bits in either direction.
  using Tiny = fixed<8, -900, fx::q_mode::rnd, fx::o_mode::sat>;
  using Huge = fixed<8, 900, fx::q_mode::rnd, fx::o_mode::sat>;
  FX_CHECK_EQ(fx::convert<Tiny>(fixed<8, 4>::from_raw(1)).raw(), 127, "saturates high");
  FX_CHECK_EQ(fx::convert<Huge>(fixed<8, 4>::from_raw(-128)).raw(), 0, "-8 rounds to 0");
  using HugeTrn = fixed<8, 900, fx::q_mode::trn>;
  using TinyWrap = fixed<8, -900, fx::q_mode::trn, fx::o_mode::wrap>;
  FX_CHECK_EQ(fx::convert<HugeTrn>(fixed<8, 4>::from_raw(-1)).raw(), -1, "floor of a tiny negative is -1 LSB");
  FX_CHECK_EQ(fx::convert<TinyWrap>(fixed<8, 4>::from_raw(3)).raw(), 0, "wrap of a huge shift keeps no bits");
}

// Sources too wide to walk: every value around each rounding boundary and range limit that
// matters, plus a deterministic spread, every mode. The pairs cover each path convert
// takes: the split in 32 or 64 bits, the range check in 32 or 64 bits, and no rounding.
std::vector<std::int64_t> probe_raws(int w, bool s, int d, std::int64_t dst_lo_src, std::int64_t dst_hi_src) {
  const std::int64_t lo = fx::detail::min_raw(w, s);
  const std::int64_t hi = fx::detail::max_raw(w, s);
  std::vector<std::int64_t> anchors{lo, hi, 0, 1, -1, dst_lo_src, dst_hi_src};
  for (int k = 0; k < w; ++k) {
    anchors.push_back(std::int64_t{1} << k);
    anchors.push_back(-(std::int64_t{1} << k));
  }
  std::uint64_t x = 0x9E3779B97F4A7C15ULL;  // xorshift64: a fixed, reproducible spread
  for (int n = 0; n < 3000; ++n) {
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    anchors.push_back(fx::detail::wrap_bits(x, w, s));
  }
  const std::int64_t step = d > 0 ? std::int64_t{1} << d : 1;
  const std::int64_t half = step / 2;
  std::vector<std::int64_t> raws;
  for (const std::int64_t a : anchors) {
    // a's grid point, then the points on either side of it and of the half-way mark.
    const std::int64_t g = a >= 0 ? a - a % step : a - (step + a % step) % step;
    for (const std::int64_t base : {a, g}) {
      for (const std::int64_t off : {-2, -1, 0, 1, 2}) {
        for (const std::int64_t h : {std::int64_t{0}, half}) {
          // |base| < 2^59 and h < 2^31 (ConvertProbes' bounds): no overflow here.
          const std::int64_t v = base + h + off;
          if (v >= lo && v <= hi) raws.push_back(v);
        }
      }
    }
  }
  return raws;
}

template <class Src, int Wd, int Id, bool Sd>
struct ConvertProbes {
  template <fx::q_mode Q, fx::o_mode O>
  void operator()() const {
    using Dst = fx::basic_fixed<Wd, Id, Sd, Q, O>;
    constexpr ref::format f{Wd, Id, Sd, Q, O};
    constexpr int d = Src::fwidth - Dst::fwidth;
    static_assert(d >= 0 && d <= 31 && Src::width <= 60 && Wd + d <= 62,
                  "probes: the arithmetic below and the reference need these bounds");
    const auto in_src = [](std::int64_t dst_raw) {
      const std::int64_t v = dst_raw * ref::ipow2(d);
      return v < Src::min_raw ? Src::min_raw : (v > Src::max_raw ? Src::max_raw : v);
    };
    for (const std::int64_t raw :
         probe_raws(Src::width, Src::is_signed, d, in_src(Dst::min_raw), in_src(Dst::max_raw))) {
      const Dst y = fx::convert<Dst>(Src::from_raw(raw));
      FX_CHECK_EQ(y.raw(), ref::round_and_fit(raw, ref::ipow2(d), f),
                  ref::describe(ref::format_of<Src>()) + " raw " + std::to_string(raw) + " -> " + ref::describe(f));
    }
  }
};

TEST(Convert, WideSourcesAtEveryBoundary) {
  // 64-bit split, 32-bit range check.
  ref::for_all_modes(ConvertProbes<fixed<40, 8>, 16, 4, true>{});
  ref::for_all_modes(ConvertProbes<ufixed<32, 4>, 16, 4, false>{});
  ref::for_all_modes(ConvertProbes<fixed<48, 2>, 17, 2, true>{});  // the carry at 32 bits
  // 64 bits throughout (the fast loop's filters: a 50-bit sum into 32 bits).
  ref::for_all_modes(ConvertProbes<fixed<50, 2>, 32, 1, true>{});
  ref::for_all_modes(ConvertProbes<fixed<49, 3>, 32, 3, true>{});
  // 32 bits throughout, at the width limits of the 32-bit path.
  ref::for_all_modes(ConvertProbes<fixed<32, 1>, 24, 1, true>{});
  ref::for_all_modes(ConvertProbes<ufixed<31, 3>, 8, 2, true>{});
  ref::for_all_modes(ConvertProbes<fixed<32, 16>, 2, 16, false>{});
  ref::for_all_modes(ConvertProbes<fixed<32, 1>, 4, 4, true>{});  // 31 bits off
  // No bits rounded off: only the range, in 32 and in 64 bits.
  ref::for_all_modes(ConvertProbes<fixed<32, 8>, 32, 8, false>{});
  ref::for_all_modes(ConvertProbes<fixed<32, 8>, 20, 8, true>{});
  ref::for_all_modes(ConvertProbes<fixed<33, 3>, 32, 3, true>{});
  ref::for_all_modes(ConvertProbes<ufixed<32, 2>, 31, 1, true>{});
}

// from_int over a span of integers, every mode, into formats with and without a fraction.
template <int W, int I, bool S>
struct FromIntSpan {
  template <fx::q_mode Q, fx::o_mode O>
  void operator()() const {
    using T = fx::basic_fixed<W, I, S, Q, O>;
    constexpr ref::format f{W, I, S, Q, O};
    for (std::int64_t v = -1000; v <= 1000; ++v) {
      FX_CHECK_EQ(fx::from_int<T>(v).raw(), ref::assign(v * ref::ipow2(ref::kScaleBits), f),
                  ref::describe(f) + " from_int " + std::to_string(v));
    }
  }
};

TEST(Convert, FromInt) {
  ref::for_all_modes(FromIntSpan<8, 4, true>{});
  ref::for_all_modes(FromIntSpan<6, 8, true>{});
  ref::for_all_modes(FromIntSpan<10, 10, false>{});
}

}  // namespace
