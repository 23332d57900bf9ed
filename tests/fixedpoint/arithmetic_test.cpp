// Exact arithmetic and comparisons, exhaustively over every pair of operand values for
// formats of up to 8 bits, against double arithmetic (exact at these sizes, and computed
// by different hardware than the integer code under test). Division against the rational
// reference model in every mode.
#include <fixedpoint/fixed.hpp>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "check_count.hpp"
#include "reference.hpp"

namespace {

using fx::fixed;
using fx::ufixed;

template <class T>
std::string value_name(std::int64_t raw) {
  return ref::describe(ref::format_of<T>()) + " raw " + std::to_string(raw);
}

template <class A, class B>
void every_pair_add_sub_mul_compare() {
  for (std::int64_t ra = A::min_raw; ra <= A::max_raw; ++ra) {
    const A a = A::from_raw(ra);
    const double va = a.to_double();
    for (std::int64_t rb = B::min_raw; rb <= B::max_raw; ++rb) {
      const B b = B::from_raw(rb);
      const double vb = b.to_double();
      const auto ctx = [&] { return value_name<A>(ra) + " with " + value_name<B>(rb); };
      // Results compared as multiples of 2^-32, exact for these formats.
      constexpr double k = 4294967296.0;
      FX_CHECK_EQ((a + b).to_double() * k, (va + vb) * k, ctx() + " a+b");
      FX_CHECK_EQ((a - b).to_double() * k, (va - vb) * k, ctx() + " a-b");
      FX_CHECK_EQ((a * b).to_double() * k, (va * vb) * k, ctx() + " a*b");
      FX_CHECK_EQ(a == b, va == vb, ctx() + " ==");
      FX_CHECK_EQ(a != b, va != vb, ctx() + " !=");
      FX_CHECK_EQ(a < b, va < vb, ctx() + " <");
      FX_CHECK_EQ(a <= b, va <= vb, ctx() + " <=");
      FX_CHECK_EQ(a > b, va > vb, ctx() + " >");
      FX_CHECK_EQ(a >= b, va >= vb, ctx() + " >=");
    }
    FX_CHECK_EQ((-a).to_double(), -va, value_name<A>(ra) + " unary minus");
  }
}

TEST(Arithmetic, EveryPairSameFormat) { every_pair_add_sub_mul_compare<fixed<8, 4>, fixed<8, 4>>(); }
TEST(Arithmetic, EveryPairNegativeI) { every_pair_add_sub_mul_compare<fixed<8, 4>, fixed<6, -1>>(); }
TEST(Arithmetic, EveryPairMixedSign) {
  every_pair_add_sub_mul_compare<ufixed<8, 3>, fixed<7, 5>>();
  every_pair_add_sub_mul_compare<fixed<4, 4>, ufixed<8, 0>>();
}
TEST(Arithmetic, EveryPairUnsigned) {
  every_pair_add_sub_mul_compare<ufixed<8, 8>, ufixed<5, 2>>();
  every_pair_add_sub_mul_compare<ufixed<8, -2>, ufixed<8, 6>>();
}
TEST(Arithmetic, EveryPairIAboveW) { every_pair_add_sub_mul_compare<fixed<8, 10>, fixed<8, 1>>(); }

// Wide operands: exact 64-bit results at the edges of the admitted widths.
TEST(Arithmetic, WideEdges) {
  using S32 = fixed<32, 16>;
  using U31 = ufixed<31, 0>;
  const auto p = S32::lowest() * S32::lowest();  // 2^62 raw, fixed<64,32>
  FX_CHECK_EQ(p.raw(), std::int64_t{1} << 62, "lowest * lowest");
  const auto m = S32::lowest() * U31::highest();  // fixed<63,16>
  FX_CHECK_EQ(m.raw(), -(std::int64_t{1} << 31) * ((std::int64_t{1} << 31) - 1), "mixed product");
  const auto s = S32::lowest() + S32::lowest();  // fixed<33,17>
  FX_CHECK_EQ(s.raw(), -(std::int64_t{1} << 32), "sum carries into bit 33");
  const auto n = -fixed<63, 1>::lowest();
  FX_CHECK_EQ(n.raw(), std::int64_t{1} << 62, "negating the most negative 63-bit value");
  using Half = fixed<64, 0>;
  using Tiny = ufixed<1, -70>;
  using U63 = ufixed<63, 63>;
  using S64 = fixed<64, 64>;
  using S64h = fixed<64, 63>;
  FX_CHECK_EQ(Half::lowest() < Tiny::epsilon(), true, "far-apart formats");
  FX_CHECK_EQ(U63::highest() > S64::highest(), false, "equal maxima");
  FX_CHECK_EQ(U63::highest() == S64::highest(), true, "equal maxima are equal");
  FX_CHECK_EQ(U63::highest() == S64h::highest(), false, "2^63-1 vs (2^63-1)/2");
}

// Results at the edge of the 32-bit path (31 / 32 bits computed in 32, 32 unsigned and 33
// in 64): the extremes and a spread of each operand, against int64 arithmetic on raws.
template <class T>
std::vector<std::int64_t> edge_raws() {
  std::vector<std::int64_t> r{T::min_raw, T::min_raw + 1, -1, 0, 1, T::max_raw - 1, T::max_raw};
  std::uint64_t x = 0x2545F4914F6CDD1DULL;
  for (int n = 0; n < 200; ++n) {
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    r.push_back(fx::detail::wrap_bits(x, T::width, T::is_signed));
  }
  std::vector<std::int64_t> in_range;
  for (const std::int64_t v : r) {
    if (v >= T::min_raw && v <= T::max_raw) in_range.push_back(v);
  }
  return in_range;
}

template <class A, class B>
void edge_pairs() {
  using Sum = fx::plus_t<A, B>;
  using Diff = fx::minus_t<A, B>;
  using Prod = fx::mult_t<A, B>;
  for (const std::int64_t ra : edge_raws<A>()) {
    for (const std::int64_t rb : edge_raws<B>()) {
      const A a = A::from_raw(ra);
      const B b = B::from_raw(rb);
      const auto ctx = [&] { return value_name<A>(ra) + " with " + value_name<B>(rb); };
      const std::int64_t sa = ra * ref::ipow2(Sum::fwidth - A::fwidth);
      const std::int64_t sb = rb * ref::ipow2(Sum::fwidth - B::fwidth);
      FX_CHECK_EQ((a + b).raw(), sa + sb, ctx() + " a+b");
      FX_CHECK_EQ((a - b).raw(), ra * ref::ipow2(Diff::fwidth - A::fwidth) - rb * ref::ipow2(Diff::fwidth - B::fwidth),
                  ctx() + " a-b");
      FX_CHECK_EQ((a * b).raw(), ra * rb, ctx() + " a*b");
      FX_CHECK_EQ(a < b, sa < sb, ctx() + " <");
      FX_CHECK_EQ(a == b, sa == sb, ctx() + " ==");
      static_assert(Prod::width <= 63);
    }
    FX_CHECK_EQ((-A::from_raw(ra)).raw(), -ra, value_name<A>(ra) + " unary minus");
  }
}

TEST(Arithmetic, ResultsAtTheThirtyTwoBitEdge) {
  edge_pairs<fixed<31, 4>, fixed<31, 4>>();    // sum and difference: 32 bits
  edge_pairs<fixed<32, 4>, fixed<31, 4>>();    // 33 bits
  edge_pairs<ufixed<30, 2>, ufixed<30, 2>>();  // unsigned sum: 31 bits
  edge_pairs<ufixed<31, 2>, ufixed<30, 2>>();  // unsigned sum: 32 bits (64-bit path)
  edge_pairs<fixed<16, 1>, fixed<16, 3>>();    // product: 32 bits
  edge_pairs<fixed<16, 1>, ufixed<16, 0>>();   // mixed product: 32 bits
  edge_pairs<ufixed<16, 0>, ufixed<15, 0>>();  // unsigned product: 31 bits
  edge_pairs<ufixed<16, 0>, ufixed<16, 0>>();  // unsigned product: 32 bits (64-bit path)
  edge_pairs<fixed<20, 1>, fixed<14, 2>>();    // product 34 bits, sum 23
  edge_pairs<fixed<12, -3>, ufixed<20, 9>>();  // fractions far apart: the sum aligns by 15
}

// add_rounded(y, t) is convert<T>(y + t) for every y and t, in every mode (those it rounds
// the step first for, and those it adds exactly for).
template <int W, int I, class X>
struct AddRoundedEveryPair {
  template <fx::q_mode Q, fx::o_mode O>
  void operator()() const {
    using T = fixed<W, I, Q, O>;
    for (std::int64_t ry = T::min_raw; ry <= T::max_raw; ++ry) {
      for (std::int64_t rt = X::min_raw; rt <= X::max_raw; ++rt) {
        const T y = T::from_raw(ry);
        const X t = X::from_raw(rt);
        FX_CHECK_EQ(fx::add_rounded(y, t).raw(), fx::convert<T>(y + t).raw(),
                    ref::describe(ref::format_of<T>()) + " raw " + std::to_string(ry) + " + " + value_name<X>(rt));
      }
    }
  }
};

TEST(Arithmetic, AddRoundedIsConvertOfTheSumEveryPairEveryMode) {
  ref::for_all_modes(AddRoundedEveryPair<6, 2, fixed<9, 4>>{});   // steps up to 2^3: saturating
  ref::for_all_modes(AddRoundedEveryPair<6, 2, fixed<10, 1>>{});  // finer step, ties
  ref::for_all_modes(AddRoundedEveryPair<5, 0, ufixed<8, 1>>{});  // unsigned step
  ref::for_all_modes(AddRoundedEveryPair<7, 3, fixed<4, 3>>{});   // coarser step: exact
}

// Division: the exact quotient rounded into Dst, every mode, every operand pair.
template <class A, class B, int Wd, int Id, bool Sd>
struct DivEveryPair {
  template <fx::q_mode Q, fx::o_mode O>
  void operator()() const {
    using Dst = fx::basic_fixed<Wd, Id, Sd, Q, O>;
    constexpr ref::format f{Wd, Id, Sd, Q, O};
    constexpr int s = B::fwidth - A::fwidth + Dst::fwidth;  // quotient in Dst LSBs
    for (std::int64_t ra = A::min_raw; ra <= A::max_raw; ++ra) {
      for (std::int64_t rb = B::min_raw; rb <= B::max_raw; ++rb) {
        const Dst q = fx::div<Dst>(A::from_raw(ra), B::from_raw(rb));
        std::int64_t want = 0;
        if (rb == 0) {
          const bool sym = Sd && O == fx::o_mode::sat_sym;
          want = ra == 0 ? 0 : (ra > 0 ? Dst::max_raw : (sym ? -Dst::max_raw : Dst::min_raw));
        } else {
          std::int64_t num = s >= 0 ? ra * ref::ipow2(s) : ra;
          std::int64_t den = s >= 0 ? rb : rb * ref::ipow2(-s);
          if (den < 0) num = -num, den = -den;
          want = ref::round_and_fit(num, den, f);
        }
        FX_CHECK_EQ(q.raw(), want, value_name<A>(ra) + " / " + value_name<B>(rb) + " -> " + ref::describe(f));
      }
    }
  }
};

TEST(Arithmetic, DivisionEveryPairEveryMode) {
  ref::for_all_modes(DivEveryPair<fixed<8, 4>, fixed<8, 4>, 8, 4, true>{});
  ref::for_all_modes(DivEveryPair<fixed<8, 4>, fixed<6, 2>, 6, 2, false>{});
  ref::for_all_modes(DivEveryPair<ufixed<7, 3>, fixed<5, -1>, 10, 8, true>{});
  ref::for_all_modes(DivEveryPair<fixed<6, 6>, ufixed<6, 1>, 6, -2, true>{});
  ref::for_all_modes(DivEveryPair<fixed<8, -2>, fixed<6, 6>, 6, 4, true>{});  // divisor scaled
}

}  // namespace
