// The documented examples and the result types, checked by the compiler: if one of these
// is wrong the suite does not build.
#include <fixedpoint/fixed.hpp>
#include <gtest/gtest.h>

#include <string>
#include <type_traits>

#include "check_count.hpp"

namespace {

using fx::fixed;
using fx::o_mode;
using fx::q_mode;
using fx::ufixed;

template <class T>
constexpr double via_double(double v) {
  return fx::from_double<T>(v).to_double();
}

// ap_fixed's examples (UG1399 "Quantization Modes" / "Overflow Modes").
static_assert(via_double<fixed<3, 2, q_mode::rnd>>(1.25) == 1.5);
static_assert(via_double<fixed<3, 2, q_mode::rnd>>(-1.25) == -1.0);
static_assert(via_double<fixed<3, 2, q_mode::rnd_zero>>(1.25) == 1.0);
static_assert(via_double<fixed<3, 2, q_mode::rnd_zero>>(-1.25) == -1.0);
static_assert(via_double<fixed<3, 2, q_mode::rnd_min_inf>>(1.25) == 1.0);
static_assert(via_double<fixed<3, 2, q_mode::rnd_min_inf>>(-1.25) == -1.5);
static_assert(via_double<fixed<3, 2, q_mode::rnd_inf>>(1.25) == 1.5);
static_assert(via_double<fixed<3, 2, q_mode::rnd_inf>>(-1.25) == -1.5);
static_assert(via_double<fixed<3, 2, q_mode::rnd_conv>>(0.75) == 1.0);
static_assert(via_double<fixed<3, 2, q_mode::rnd_conv>>(-1.25) == -1.0);
static_assert(via_double<fixed<3, 2, q_mode::trn>>(1.25) == 1.0);
static_assert(via_double<fixed<3, 2, q_mode::trn>>(-1.25) == -1.5);
static_assert(via_double<fixed<3, 2, q_mode::trn_zero>>(1.25) == 1.0);
static_assert(via_double<fixed<3, 2, q_mode::trn_zero>>(-1.25) == -1.0);
static_assert(via_double<fixed<4, 4, q_mode::trn, o_mode::sat>>(-19.0) == -8.0);
static_assert(via_double<fixed<4, 4, q_mode::trn, o_mode::sat>>(19.0) == 7.0);
static_assert(via_double<fixed<4, 4, q_mode::trn, o_mode::sat_sym>>(-19.0) == -7.0);
static_assert(via_double<fixed<4, 4, q_mode::trn, o_mode::sat_sym>>(-8.0) == -7.0);
static_assert(via_double<fixed<4, 4, q_mode::trn, o_mode::wrap>>(19.0) == 3.0);
static_assert(via_double<fixed<4, 4, q_mode::trn, o_mode::wrap>>(-19.0) == -3.0);
static_assert(via_double<fixed<4, 4, q_mode::trn, o_mode::sat_zero>>(19.0) == 0.0);
static_assert(via_double<fixed<4, 4, q_mode::trn, o_mode::sat_zero>>(-19.0) == 0.0);
static_assert(via_double<ufixed<4, 4, q_mode::trn, o_mode::sat>>(-3.0) == 0.0);
static_assert(via_double<ufixed<4, 4, q_mode::trn, o_mode::sat_sym>>(19.0) == 15.0);
// A rounding carry that overflows: 7.5 rounds to 8, which does not fit fixed<4,4>.
static_assert(via_double<fixed<4, 4, q_mode::rnd, o_mode::wrap>>(7.5) == -8.0);
static_assert(via_double<fixed<4, 4, q_mode::rnd, o_mode::sat>>(7.5) == 7.0);
// Negative I (all bits fractional, value below 2^-2) and I > W (LSB of 4).
static_assert(via_double<fixed<4, -2, q_mode::rnd>>(0.01) == 0.015625);
static_assert(via_double<fixed<4, 6, q_mode::rnd>>(9.0) == 8.0);
static_assert(via_double<fixed<4, 6, q_mode::rnd>>(10.0) == 12.0);
// Non-finite and signed zero.
static_assert(fx::from_double<fixed<8, 4>>(__builtin_nan("")).raw() == 0);
static_assert(fx::from_double<fixed<8, 4>>(__builtin_inf()).raw() == 127);
static_assert(fx::from_double<fixed<8, 4>>(-__builtin_inf()).raw() == -128);
static_assert(fx::from_double<fixed<8, 4, q_mode::trn, o_mode::sat_sym>>(-__builtin_inf()).raw() == -127);
static_assert(fx::from_double<fixed<8, 4, q_mode::trn>>(-0.0).raw() == 0);

// Result types follow ap_fixed.
using S84 = fixed<8, 4>;
using S62 = fixed<6, 2>;
using U84 = ufixed<8, 4>;
using U6m1 = ufixed<6, -1>;
static_assert(std::is_same_v<decltype(S84{} * S62{}), fixed<14, 6>>);
static_assert(std::is_same_v<decltype(U84{} * U84{}), ufixed<16, 8>>);
static_assert(std::is_same_v<decltype(U84{} * S62{}), fixed<14, 6>>);
static_assert(std::is_same_v<decltype(S84{} + S62{}), fixed<9, 5>>);
static_assert(std::is_same_v<decltype(U84{} + U84{}), ufixed<9, 5>>);
static_assert(std::is_same_v<decltype(U84{} + S62{}), fixed<10, 6>>);  // 5 int bits + carry
static_assert(std::is_same_v<decltype(U84{} - U84{}), fixed<10, 6>>);  // a difference is signed
static_assert(std::is_same_v<decltype(U6m1{} + U84{}), ufixed<12, 5>>);
static_assert(std::is_same_v<decltype(-S84{}), fixed<9, 5>>);
static_assert(std::is_same_v<decltype(-U84{}), fixed<9, 5>>);
static_assert(std::is_same_v<decltype(fx::shl<3>(S84{})), fixed<8, 7>>);
static_assert(std::is_same_v<decltype(fx::shr<5>(U84{})), ufixed<8, -1>>);
static_assert(std::is_same_v<decltype(fixed<32, 16>{} * fixed<32, 16>{}), fixed<64, 32>>);
static_assert(std::is_same_v<fixed<16, 1>::storage_type, std::int32_t>);
static_assert(std::is_same_v<ufixed<33, 1>::storage_type, std::uint64_t>);
static_assert(S84::width == 8 && S84::iwidth == 4 && S84::fwidth == 4);

// Exact arithmetic and comparisons, at compile time.
constexpr auto a = fx::from_double<fixed<8, 4>>(-3.25);
constexpr auto b = fx::from_double<ufixed<6, 2>>(1.75);
static_assert((a * b).to_double() == -5.6875);
static_assert((a + b).to_double() == -1.5);
static_assert((a - b).to_double() == -5.0);
static_assert((-a).to_double() == 3.25);
static_assert(a < b && b > a && a != b && !(a == b) && a <= a && b >= b);
static_assert(fx::from_double<fixed<4, 2>>(1.5) == fx::from_double<fixed<16, 9>>(1.5));
static_assert(fx::shl<2>(b).to_double() == 7.0 && fx::shr<2>(b).to_double() == 0.4375);
static_assert(fx::div<fixed<8, 4, q_mode::rnd>>(fx::from_double<fixed<8, 4>>(1.0), fx::from_double<fixed<8, 4>>(3.0))
                  .to_double() == 0.3125);
static_assert(fx::div<fixed<8, 4, q_mode::trn, o_mode::sat>>(fx::from_double<fixed<8, 4>>(-1.0), fixed<8, 4>{}).raw() ==
              -128);
static_assert(fixed<4, 4>::from_raw(9).raw() == -7 && ufixed<4, 4>::from_raw(-1).raw() == 15);

// The same examples evaluated at run time: the compiler's constant evaluator and the
// generated code must agree (inputs go through volatile so nothing is folded).
template <class T>
double at_run_time(double v) {
  volatile double in = v;
  return fx::from_double<T>(in).to_double();
}

TEST(Examples, RunTimeMatchesCompileTime) {
  struct Case {
    double (*fn)(double);
    double in, want;
  };
  const Case cases[] = {
      {at_run_time<fixed<3, 2, q_mode::rnd>>, 1.25, 1.5},
      {at_run_time<fixed<3, 2, q_mode::rnd>>, -1.25, -1.0},
      {at_run_time<fixed<3, 2, q_mode::rnd_conv>>, -1.25, -1.0},
      {at_run_time<fixed<4, 4, q_mode::trn, o_mode::sat>>, -19.0, -8.0},
      {at_run_time<fixed<4, 4, q_mode::trn, o_mode::sat_sym>>, -19.0, -7.0},
      {at_run_time<fixed<4, 4, q_mode::trn, o_mode::sat_sym>>, -8.0, -7.0},
      {at_run_time<fixed<4, 4, q_mode::trn, o_mode::wrap>>, 19.0, 3.0},
      {at_run_time<fixed<4, 4, q_mode::trn, o_mode::sat_zero>>, 19.0, 0.0},
      {at_run_time<fixed<4, 4, q_mode::rnd, o_mode::wrap>>, 7.5, -8.0},
      {at_run_time<fixed<4, 6, q_mode::rnd>>, 10.0, 12.0},
  };
  for (const Case& c : cases) {
    const double got = c.fn(c.in);
    EXPECT_EQ(got, c.want) << "input " << c.in;
    FX_CHECK_EQ(got * 16, c.want * 16, "run-time example (x16), input " + std::to_string(c.in));
  }
}

}  // namespace
