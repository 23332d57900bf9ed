// Fixed-point numbers with the semantics of AMD/Xilinx ap_fixed / ap_ufixed.
//
// A value of fx::fixed<W, I, Q, O> is raw * 2^(I - W), raw a W-bit two's complement
// integer (fx::ufixed: a W-bit unsigned integer). I counts the integer bits including the
// sign bit and may be negative or larger than W. Q and O decide what happens when a value
// is *assigned into* the type (convert, from_double, div): first the value is quantised to
// a multiple of 2^(I - W) by Q, then a value outside the range is handled by O. A rounding
// carry can itself overflow, which is why the order matters.
//
// Arithmetic never rounds: a * b, a + b, a - b and -a return a type wide enough for the
// exact result (ap_fixed's rules), and a result that would need more than 64 bits is a
// compile error. Rounding happens only where the code says so, with fx::convert<Dst> (or
// fx::add_rounded, which is convert of a sum).
//
// Everything is constexpr and noexcept, uses only 32- and 64-bit integer arithmetic (32
// wherever every value involved fits, which on a 32-bit core halves the cost; no __int128,
// no long double, no floating point except in to_double), and has no undefined behaviour:
// shifts of negative numbers and narrowing conversions are written out so that the result
// is the same on every compiler and architecture.
#pragma once

#include <cstdint>
#include <type_traits>

namespace fx {

enum class q_mode {
  trn,          // floor (toward -inf); ap_fixed AP_TRN
  trn_zero,     // toward zero; AP_TRN_ZERO
  rnd,          // nearest, ties toward +inf; AP_RND
  rnd_zero,     // nearest, ties toward zero; AP_RND_ZERO
  rnd_min_inf,  // nearest, ties toward -inf; AP_RND_MIN_INF
  rnd_inf,      // nearest, ties away from zero; AP_RND_INF
  rnd_conv,     // nearest, ties to even; AP_RND_CONV
};

enum class o_mode {
  wrap,      // keep the low W bits (modulo 2^W); AP_WRAP
  sat,       // clamp to [lowest, highest]; AP_SAT
  sat_zero,  // any out-of-range value becomes 0; AP_SAT_ZERO
  sat_sym,   // signed: clamp to [-highest, highest], the most negative raw value included;
             // unsigned: same as sat; AP_SAT_SYM
};

// Bounds on the template arguments. Stored values need at most 32 bits; exact
// intermediate results (products, sums) may use up to 64 (63 for unsigned, so that every
// raw value fits std::int64_t). |I| is bounded so that every value is a finite double.
inline constexpr int max_width_signed = 64;
inline constexpr int max_width_unsigned = 63;
inline constexpr int max_abs_iwidth = 960;

template <int W, int I, bool S, q_mode Q, o_mode O>
class basic_fixed;

template <int W, int I, q_mode Q = q_mode::trn, o_mode O = o_mode::wrap>
using fixed = basic_fixed<W, I, true, Q, O>;
template <int W, int I, q_mode Q = q_mode::trn, o_mode O = o_mode::wrap>
using ufixed = basic_fixed<W, I, false, Q, O>;

template <class T>
struct is_fixed : std::false_type {};
template <int W, int I, bool S, q_mode Q, o_mode O>
struct is_fixed<basic_fixed<W, I, S, Q, O>> : std::true_type {};
template <class T>
inline constexpr bool is_fixed_v = is_fixed<T>::value;

namespace detail {

// Largest and smallest raw value of a format; both fit std::int64_t by the width bounds.
constexpr std::int64_t max_raw(int w, bool s) noexcept {
  const int bits = s ? w - 1 : w;
  return bits >= 63 ? INT64_MAX : static_cast<std::int64_t>((std::uint64_t{1} << bits) - 1U);
}
constexpr std::int64_t min_raw(int w, bool s) noexcept {
  if (!s) return 0;
  return w >= 64 ? INT64_MIN : -static_cast<std::int64_t>(std::uint64_t{1} << (w - 1));
}

// uint64 -> int64 by two's complement, defined for every input (a plain cast is only
// implementation-defined in C++17, but we promise the same bits everywhere).
constexpr std::int64_t to_signed(std::uint64_t u) noexcept {
  return u <= static_cast<std::uint64_t>(INT64_MAX) ? static_cast<std::int64_t>(u) : -static_cast<std::int64_t>(~u) - 1;
}

// floor(r / 2^d) for 0 <= d below T's width, without right-shifting a negative number;
// in T's arithmetic, so 32 bits where the caller's values fit them.
template <class T>
constexpr T floor_shr_in(T r, int d) noexcept {
  return r >= 0 ? static_cast<T>(r >> d) : static_cast<T>(~((~r) >> d));
}

// floor(r / 2^d) for d >= 0.
constexpr std::int64_t floor_shr(std::int64_t r, int d) noexcept {
  if (d >= 63) return r < 0 ? -1 : 0;
  return floor_shr_in(r, d);
}

// The low w bits of u as a value of a w-bit format (sign-extended when signed).
constexpr std::int64_t wrap_bits(std::uint64_t u, int w, bool s) noexcept {
  if (w >= 64) return to_signed(u);
  const std::uint64_t mask = (std::uint64_t{1} << w) - 1U;
  std::uint64_t m = u & mask;
  if (s && ((m >> (w - 1)) & 1U) != 0) m |= ~mask;
  return to_signed(m);
}

// r * 2^k as uint64 bits, k >= 0 (bits shifted past 64 are gone, which is what wrap wants).
constexpr std::uint64_t shl_bits(std::int64_t r, int k) noexcept {
  return k >= 64 ? 0U : static_cast<std::uint64_t>(r) << k;
}

// ---- 32-bit paths ----
// A format whose raw values all fit std::int32_t is computed in 32 bits: on a 32-bit core
// every 64-bit step costs two to four instructions, and the results are the same.
constexpr bool fits_int32(int w, bool s) noexcept { return s ? w <= 32 : w <= 31; }

constexpr std::int32_t to_signed32(std::uint32_t u) noexcept {
  return u <= static_cast<std::uint32_t>(INT32_MAX) ? static_cast<std::int32_t>(u) : -static_cast<std::int32_t>(~u) - 1;
}

// A real value seen from the destination's LSB: floor part plus what the fraction is.
struct split {
  std::int64_t floor;  // |floor| <= 2^62, so floor + 1 cannot overflow
  bool exact;          // fraction == 0
  int half;            // sign of (fraction - 1/2)
};

// floor(r / 2^d) with the fraction classified, for 1 <= d below T's width, in T's
// arithmetic.
template <class T>
constexpr split split_shr_in(T r, int d) noexcept {
  using U = std::make_unsigned_t<T>;
  const U rem = static_cast<U>(r) & static_cast<U>((U{1} << d) - 1U);
  const U half = static_cast<U>(U{1} << (d - 1));
  return split{floor_shr_in(r, d), rem == 0, rem < half ? -1 : (rem > half ? 1 : 0)};
}

// floor(r / 2^d), d >= 1, with the fraction classified.
constexpr split split_shr(std::int64_t r, int d) noexcept {
  if (d > 64) {
    // |r| < 2^63 <= 2^(d-2): the fraction is r / 2^d (r >= 0) or 1 + r / 2^d (r < 0),
    // both strictly away from 1/2.
    return split{r < 0 ? -1 : 0, r == 0, r < 0 ? 1 : -1};
  }
  if (d < 64) return split_shr_in(r, d);
  // d = 64: every bit of r is fraction.
  const std::uint64_t ur = static_cast<std::uint64_t>(r);
  const std::uint64_t half = std::uint64_t{1} << 63;
  return split{r < 0 ? -1 : 0, ur == 0, ur < half ? -1 : (ur > half ? 1 : 0)};
}

// The integer that quantisation mode q picks for the value floor + fraction.
template <q_mode Q>
constexpr std::int64_t round_split(const split& v) noexcept {
  const std::int64_t lo = v.floor;
  if (v.exact) return lo;
  const bool negative = lo < 0;  // the value lies in (lo, lo + 1), so its sign is lo's
  switch (Q) {
    case q_mode::trn: return lo;
    case q_mode::trn_zero: return negative ? lo + 1 : lo;
    default: break;
  }
  if (v.half < 0) return lo;
  if (v.half > 0) return lo + 1;
  switch (Q) {  // an exact tie
    case q_mode::rnd: return lo + 1;
    case q_mode::rnd_zero: return negative ? lo + 1 : lo;
    case q_mode::rnd_min_inf: return lo;
    case q_mode::rnd_inf: return negative ? lo : lo + 1;
    case q_mode::rnd_conv: return (lo & 1) == 0 ? lo : lo + 1;
    default: return lo;
  }
}

// Overflow handling of an integer already in destination LSB units. `wrapped` is the raw
// value wrap mode would produce; `positive` says on which side the value left the range.
template <int W, bool S, o_mode O>
constexpr std::int64_t overflow_raw(bool positive, std::int64_t wrapped) noexcept {
  constexpr std::int64_t hi = max_raw(W, S);
  constexpr std::int64_t lo = (O == o_mode::sat_sym && S) ? -hi : min_raw(W, S);
  switch (O) {
    case o_mode::wrap: return wrapped;
    case o_mode::sat_zero: return 0;
    default: return positive ? hi : lo;
  }
}

template <int W, bool S, o_mode O>
constexpr std::int64_t fit_raw(std::int64_t v) noexcept {
  constexpr std::int64_t hi = max_raw(W, S);
  constexpr std::int64_t lo = min_raw(W, S);
  if (v > hi) return overflow_raw<W, S, O>(true, wrap_bits(static_cast<std::uint64_t>(v), W, S));
  if (v < lo) return overflow_raw<W, S, O>(false, wrap_bits(static_cast<std::uint64_t>(v), W, S));
  if (O == o_mode::sat_sym && S && v == lo) return -hi;
  return v;
}

// fit_raw for a value known to fit 32 bits: the range checks in 32-bit compares.
template <int W, bool S, o_mode O>
constexpr std::int64_t fit_raw32(std::int32_t v) noexcept {
  constexpr std::int64_t hi = max_raw(W, S);
  constexpr std::int64_t lo = min_raw(W, S);
  constexpr std::int32_t hi32 = hi < INT32_MAX ? static_cast<std::int32_t>(hi) : INT32_MAX;
  constexpr std::int32_t lo32 = lo > INT32_MIN ? static_cast<std::int32_t>(lo) : INT32_MIN;
  const auto wrapped = [v] { return wrap_bits(static_cast<std::uint64_t>(std::int64_t{v}), W, S); };
  if (v > hi32) return overflow_raw<W, S, O>(true, wrapped());
  if (v < lo32) return overflow_raw<W, S, O>(false, wrapped());
  if (O == o_mode::sat_sym && S && std::int64_t{v} == lo) return -hi;
  return v;
}

// The raw value of destination format (W, I, S, Q, O) for the exact real r * 2^-fs.
template <int W, int I, bool S, q_mode Q, o_mode O>
constexpr std::int64_t quantise(std::int64_t r, int fs) noexcept {
  constexpr int fd = W - I;
  const int d = fs - fd;
  if (d > 0) return fit_raw<W, S, O>(round_split<Q>(split_shr(r, d)));
  if (d == 0) return fit_raw<W, S, O>(r);
  if (r == 0) return 0;
  // Scaling up by 2^k is exact; only the range can be exceeded.
  const int k = -d;
  constexpr std::int64_t hi = max_raw(W, S);
  constexpr std::int64_t lo = min_raw(W, S);
  const std::uint64_t bits = shl_bits(r, k);
  if (r > 0) {
    if (k >= 63 || r > (hi >> k)) return overflow_raw<W, S, O>(true, wrap_bits(bits, W, S));
  } else {
    // lo / 2^k is an integer while k <= W - 1 (lo = -2^(W-1)); beyond, no negative fits.
    const bool fits = S && k <= W - 1 && r >= floor_shr(lo, k);
    if (!fits) return overflow_raw<W, S, O>(false, wrap_bits(bits, W, S));
  }
  return fit_raw<W, S, O>(to_signed(bits));
}

// quantise for a source of width SW (signed SS) known at compile time, rounding off D >= 1
// bits: the same result, with the split in 32-bit arithmetic when the source fits 32 bits
// and the range check in 32-bit compares when the rounded value does.
// floor((r + k) / 2^D) for the modes where k is simple: floor (k = 0), nearest with ties up
// (k = 2^(D-1)) and nearest with ties to even (k = 2^(D-1) - 1 + the floor's low bit, so a
// tie rounds up exactly when the floor is odd). One add and one shift instead of the split;
// the caller leaves the sum a bit of headroom in T.
template <q_mode Q, int D, class T>
constexpr T round_shift(T r) noexcept {
  using U = std::make_unsigned_t<T>;
  constexpr T half = static_cast<T>(T{1} << (D - 1));
  T k = 0;
  if constexpr (Q == q_mode::rnd) {
    k = half;
  } else if constexpr (Q == q_mode::rnd_conv) {
    k = static_cast<T>(half - 1 + static_cast<T>((static_cast<U>(r) >> D) & 1U));
  }
  return floor_shr_in(static_cast<T>(r + k), D);
}

template <int W, int I, bool S, q_mode Q, o_mode O, int D, int SW, bool SS>
constexpr std::int64_t quantise_down(std::int64_t r) noexcept {
  static_assert(D >= 1);
  // The floor has SW - D bits (signed) or SW - D value bits (unsigned); with the rounding
  // carry it still fits 32 bits when this holds.
  constexpr bool result32 = SS ? SW - D <= 31 : SW - D <= 30;
  if constexpr (Q == q_mode::trn || Q == q_mode::rnd || Q == q_mode::rnd_conv) {
    // r + k needs one bit more than the source (and a sign bit if unsigned).
    constexpr int sum_bits = SS ? SW + 1 : SW + 2;
    if constexpr (sum_bits <= 32 && D <= 31) {
      return fit_raw32<W, S, O>(round_shift<Q, D>(static_cast<std::int32_t>(r)));
    } else if constexpr (sum_bits <= 64 && D <= 62) {
      const std::int64_t q = round_shift<Q, D>(r);
      if constexpr (result32) {
        return fit_raw32<W, S, O>(static_cast<std::int32_t>(q));
      } else {
        return fit_raw<W, S, O>(q);
      }
    }
  }
  split v{};
  if constexpr (fits_int32(SW, SS) && D <= 31) {
    v = split_shr_in(static_cast<std::int32_t>(r), D);
  } else {
    v = split_shr(r, D);
  }
  if constexpr (result32) {
    return fit_raw32<W, S, O>(static_cast<std::int32_t>(round_split<Q>(v)));
  } else {
    return fit_raw<W, S, O>(round_split<Q>(v));
  }
}

constexpr int max_int(int a, int b) noexcept { return a > b ? a : b; }

// Exact three-way comparison of ra * 2^-fa and rb * 2^-fb, never overflowing.
constexpr int compare(std::int64_t ra, int fa, std::int64_t rb, int fb) noexcept {
  if (fa == fb) return ra < rb ? -1 : (ra > rb ? 1 : 0);
  if (fa < fb) return -compare(rb, fb, ra, fa);
  const split a = split_shr(ra, fa - fb);  // a = a.floor + fraction, in b's units
  if (a.floor < rb) return -1;
  if (a.floor > rb) return 1;
  return a.exact ? 0 : 1;
}

constexpr double pow2(int e) noexcept {
  // Exact: every power of two from 2^-1074 to 2^1023 is a double, and halving or doubling
  // one is exact.
  double p = 1.0;
  for (int i = 0; i < e; ++i) p *= 2.0;
  for (int i = 0; i > e; --i) p *= 0.5;
  return p;
}

template <int W, int I, bool S>
struct check_format {
  static_assert(W >= 1, "fx: width must be at least 1");
  static_assert(S ? W <= max_width_signed : W <= max_width_unsigned,
                "fx: value needs more than 64 bits (63 for unsigned)");
  static_assert(I >= -max_abs_iwidth && I <= max_abs_iwidth, "fx: integer width out of range");
  static constexpr bool ok = true;
};

}  // namespace detail

template <int W, int I, bool S, q_mode Q, o_mode O>
class basic_fixed {
  static_assert(detail::check_format<W, I, S>::ok);

 public:
  static constexpr int width = W;
  static constexpr int iwidth = I;
  static constexpr int fwidth = W - I;  // fractional bits; may be negative or exceed W
  static constexpr bool is_signed = S;
  static constexpr q_mode quantisation = Q;
  static constexpr o_mode overflow = O;
  static constexpr std::int64_t max_raw = detail::max_raw(W, S);
  static constexpr std::int64_t min_raw = detail::min_raw(W, S);

  // W <= 32 is stored in 32 bits: state structs stay compact and ARM does 32-bit maths.
  using storage_type = std::conditional_t<(W <= 32), std::conditional_t<S, std::int32_t, std::uint32_t>,
                                          std::conditional_t<S, std::int64_t, std::uint64_t>>;

  constexpr basic_fixed() noexcept = default;

  // The low W bits of r (wrap), as ap_fixed's range assignment does.
  static constexpr basic_fixed from_raw(std::int64_t r) noexcept {
    basic_fixed x;
    x.raw_ = static_cast<storage_type>(detail::wrap_bits(static_cast<std::uint64_t>(r), W, S));
    return x;
  }

  // For results already in [min_raw, max_raw], which exact arithmetic and quantisation
  // produce by construction: from_raw's wrap would be an identity the compiler cannot
  // always see through, and on a 32-bit core it costs more than the operation itself.
  static constexpr basic_fixed from_fitting_raw(std::int64_t r) noexcept {
    basic_fixed x;
    x.raw_ = static_cast<storage_type>(r);
    return x;
  }

  constexpr std::int64_t raw() const noexcept { return static_cast<std::int64_t>(raw_); }

  // Exact for W <= 53 (every stored format); wider intermediates round to nearest once.
  constexpr double to_double() const noexcept {
    constexpr double lsb = detail::pow2(I - W);
    // From the storage type: a 32-bit integer converts in one instruction on a 32-bit core,
    // a 64-bit one in a library call.
    return static_cast<double>(raw_) * lsb;
  }

  static constexpr basic_fixed highest() noexcept { return from_raw(max_raw); }
  static constexpr basic_fixed lowest() noexcept { return from_raw(min_raw); }
  static constexpr basic_fixed epsilon() noexcept { return from_raw(1); }

 private:
  storage_type raw_ = 0;
};

// ---- conversions --------------------------------------------------------------------

namespace detail {
// Every value of Src is a value of Dst, so converting is a left shift: Dst's grid is at
// least as fine and its range covers Src's (sat_sym excludes Dst's most negative raw
// value, so there the range must be strictly larger).
template <class Dst, class Src>
constexpr bool widens() noexcept {
  if (Dst::fwidth < Src::fwidth) return false;
  if (!Dst::is_signed) return !Src::is_signed && Dst::iwidth >= Src::iwidth;
  const int need = Src::iwidth + (Src::is_signed ? 0 : 1);
  return Dst::overflow == o_mode::sat_sym ? Dst::iwidth > need : Dst::iwidth >= need;
}
}  // namespace detail

template <class Dst, int W, int I, bool S, q_mode Q, o_mode O>
constexpr Dst convert(basic_fixed<W, I, S, Q, O> src) noexcept {
  static_assert(is_fixed_v<Dst>, "fx::convert: destination must be an fx type");
  using Src = basic_fixed<W, I, S, Q, O>;
  constexpr int d = Src::fwidth - Dst::fwidth;  // bits rounded off
  if constexpr (detail::widens<Dst, Src>()) {
    return Dst::from_fitting_raw(detail::to_signed(detail::shl_bits(src.raw(), Dst::fwidth - Src::fwidth)));
  } else if constexpr (detail::fits_int32(W, S) && d == 0) {
    return Dst::from_fitting_raw(
        detail::fit_raw32<Dst::width, Dst::is_signed, Dst::overflow>(static_cast<std::int32_t>(src.raw())));
  } else if constexpr (d >= 1) {
    return Dst::from_fitting_raw(
        detail::quantise_down<Dst::width, Dst::iwidth, Dst::is_signed, Dst::quantisation, Dst::overflow, d, W, S>(
            src.raw()));
  } else {
    return Dst::from_fitting_raw(
        detail::quantise<Dst::width, Dst::iwidth, Dst::is_signed, Dst::quantisation, Dst::overflow>(src.raw(), W - I));
  }
}

// An integer, as if it were a double with that value (quantised and range-checked by Dst).
template <class Dst>
constexpr Dst from_int(std::int64_t v) noexcept {
  return Dst::from_fitting_raw(
      detail::quantise<Dst::width, Dst::iwidth, Dst::is_signed, Dst::quantisation, Dst::overflow>(v, 0));
}

// Exact under Dst's modes, using only integer operations on the double's bits. NaN gives 0;
// +inf the largest and -inf the smallest value Dst can hold (-highest under sat_sym).
template <class Dst>
constexpr Dst from_double(double v) noexcept {
  static_assert(is_fixed_v<Dst>, "fx::from_double: destination must be an fx type");
  const auto bits = __builtin_bit_cast(std::uint64_t, v);
  const bool negative = (bits >> 63) != 0;
  const int exponent = static_cast<int>((bits >> 52) & 0x7FFU);
  const std::uint64_t mantissa = bits & ((std::uint64_t{1} << 52) - 1U);
  constexpr bool symmetric = Dst::is_signed && Dst::overflow == o_mode::sat_sym;
  if (exponent == 0x7FF) {
    if (mantissa != 0) return Dst{};
    if (!negative) return Dst::highest();
    return symmetric ? Dst::from_raw(-Dst::max_raw) : Dst::lowest();
  }
  // value = m * 2^e exactly, |m| < 2^53.
  const std::int64_t m = static_cast<std::int64_t>(exponent == 0 ? mantissa : (mantissa | (std::uint64_t{1} << 52)));
  const int e = (exponent == 0 ? 1 : exponent) - 1075;
  return Dst::from_fitting_raw(
      detail::quantise<Dst::width, Dst::iwidth, Dst::is_signed, Dst::quantisation, Dst::overflow>(negative ? -m : m,
                                                                                                  -e));
}

// ---- result types of exact arithmetic (ap_fixed's rules) ----------------------------

template <class A, class B>
struct mult_type {
  using type = fixed<A::width + B::width, A::iwidth + B::iwidth>;
};
template <int W1, int I1, q_mode Q1, o_mode O1, int W2, int I2, q_mode Q2, o_mode O2>
struct mult_type<ufixed<W1, I1, Q1, O1>, ufixed<W2, I2, Q2, O2>> {
  using type = ufixed<W1 + W2, I1 + I2>;
};

// Sum and difference: the fraction of the finer operand, and integer bits for the larger
// range plus one for the carry (an unsigned operand needs one more bit to sit in a signed
// result). A difference is always signed.
template <class A, class B, bool Signed>
struct addsub_type {
  static constexpr bool s = Signed;
  static constexpr int ia = A::iwidth + ((s && !A::is_signed) ? 1 : 0);
  static constexpr int ib = B::iwidth + ((s && !B::is_signed) ? 1 : 0);
  static constexpr int i = detail::max_int(ia, ib) + 1;
  static constexpr int f = detail::max_int(A::fwidth, B::fwidth);
  using type = basic_fixed<i + f, i, s, q_mode::trn, o_mode::wrap>;
};
template <class A, class B>
using plus_t = typename addsub_type<A, B, A::is_signed || B::is_signed>::type;
template <class A, class B>
using minus_t = typename addsub_type<A, B, true>::type;
template <class A, class B>
using mult_t = typename mult_type<A, B>::type;
template <class A>
using neg_t = fixed<A::width + 1, A::iwidth + 1>;

namespace detail {
// The raw value of x in a format with `f` fractional bits, f >= x's; exact by construction
// of the callers' result types.
template <class X>
constexpr std::int64_t align(X x, int f) noexcept {
  return to_signed(shl_bits(x.raw(), f - X::fwidth));
}
// x's raw value, typed int32 (then widened) when every value of its format fits int32.
template <class X>
constexpr std::int64_t raw_as_int32_if_fits(X x) noexcept {
  if constexpr (fits_int32(X::width, X::is_signed)) {
    return static_cast<std::int32_t>(x.raw());
  } else {
    return x.raw();
  }
}
// The same as 32-bit two's complement bits, for results that fit 32 bits.
template <class X>
constexpr std::uint32_t align32(X x, int f) noexcept {
  return static_cast<std::uint32_t>(x.raw()) << (f - X::fwidth);
}
}  // namespace detail

template <int W1, int I1, bool S1, q_mode Q1, o_mode O1, int W2, int I2, bool S2, q_mode Q2, o_mode O2>
constexpr auto operator*(basic_fixed<W1, I1, S1, Q1, O1> a, basic_fixed<W2, I2, S2, Q2, O2> b) noexcept {
  using R = mult_t<basic_fixed<W1, I1, S1, Q1, O1>, basic_fixed<W2, I2, S2, Q2, O2>>;
  if constexpr (detail::fits_int32(R::width, R::is_signed)) {
    // The exact product fits 32 bits, so its low 32 bits are it.
    return R::from_fitting_raw(
        detail::to_signed32(static_cast<std::uint32_t>(a.raw()) * static_cast<std::uint32_t>(b.raw())));
  } else {
    // |a * b| < 2^63 for every pair the width bound admits. Operands that fit int32 go in
    // as int32: a 32 x 32 -> 64 multiply is one instruction on a 32-bit core when both are
    // signed, where an unsigned one costs a correction.
    return R::from_fitting_raw(detail::raw_as_int32_if_fits(a) * detail::raw_as_int32_if_fits(b));
  }
}

template <int W1, int I1, bool S1, q_mode Q1, o_mode O1, int W2, int I2, bool S2, q_mode Q2, o_mode O2>
constexpr auto operator+(basic_fixed<W1, I1, S1, Q1, O1> a, basic_fixed<W2, I2, S2, Q2, O2> b) noexcept {
  using R = plus_t<basic_fixed<W1, I1, S1, Q1, O1>, basic_fixed<W2, I2, S2, Q2, O2>>;
  if constexpr (detail::fits_int32(R::width, R::is_signed)) {
    return R::from_fitting_raw(detail::to_signed32(detail::align32(a, R::fwidth) + detail::align32(b, R::fwidth)));
  } else {
    return R::from_fitting_raw(detail::align(a, R::fwidth) + detail::align(b, R::fwidth));
  }
}

template <int W1, int I1, bool S1, q_mode Q1, o_mode O1, int W2, int I2, bool S2, q_mode Q2, o_mode O2>
constexpr auto operator-(basic_fixed<W1, I1, S1, Q1, O1> a, basic_fixed<W2, I2, S2, Q2, O2> b) noexcept {
  using R = minus_t<basic_fixed<W1, I1, S1, Q1, O1>, basic_fixed<W2, I2, S2, Q2, O2>>;
  if constexpr (detail::fits_int32(R::width, R::is_signed)) {
    return R::from_fitting_raw(detail::to_signed32(detail::align32(a, R::fwidth) - detail::align32(b, R::fwidth)));
  } else {
    return R::from_fitting_raw(detail::align(a, R::fwidth) - detail::align(b, R::fwidth));
  }
}

template <int W, int I, bool S, q_mode Q, o_mode O>
constexpr auto operator-(basic_fixed<W, I, S, Q, O> a) noexcept {
  using R = neg_t<basic_fixed<W, I, S, Q, O>>;
  if constexpr (detail::fits_int32(R::width, true)) {
    return R::from_fitting_raw(detail::to_signed32(0U - static_cast<std::uint32_t>(a.raw())));
  } else {
    return R::from_fitting_raw(-a.raw());  // |a| <= 2^63 - 1 by the width bound of R
  }
}

// ---- exact comparisons across formats -----------------------------------------------

namespace detail {
// Both operands on the finer grid, when the coarser one still fits 63 bits there: then
// the raw values compare directly (in 32 bits when both fit).
template <class A, class B>
constexpr bool aligns() noexcept {
  return A::fwidth >= B::fwidth ? B::width + (A::fwidth - B::fwidth) <= 63 : A::width + (B::fwidth - A::fwidth) <= 63;
}
template <class A, class B>
constexpr bool aligns32() noexcept {
  constexpr int f = max_int(A::fwidth, B::fwidth);
  return fits_int32(A::width + (f - A::fwidth), A::is_signed) && fits_int32(B::width + (f - B::fwidth), B::is_signed);
}
template <class A, class B, class Op>
constexpr bool compare_aligned(A a, B b, Op op) noexcept {
  constexpr int f = max_int(A::fwidth, B::fwidth);
  if constexpr (aligns32<A, B>()) {
    return op(to_signed32(align32(a, f)), to_signed32(align32(b, f)));
  } else {
    return op(align(a, f), align(b, f));
  }
}
}  // namespace detail

// Exact three-way comparison across formats: -1, 0 or 1.
template <class A, class B>
constexpr int compare(A a, B b) noexcept {
  static_assert(is_fixed_v<A> && is_fixed_v<B>, "fx::compare: fx types only");
  if constexpr (detail::aligns<A, B>()) {
    if (detail::compare_aligned(a, b, [](auto x, auto y) { return x < y; })) return -1;
    return detail::compare_aligned(a, b, [](auto x, auto y) { return x > y; }) ? 1 : 0;
  } else {
    return detail::compare(a.raw(), A::fwidth, b.raw(), B::fwidth);
  }
}

#define FX_COMPARISON(op)                                                                                     \
  template <int W1, int I1, bool S1, q_mode Q1, o_mode O1, int W2, int I2, bool S2, q_mode Q2, o_mode O2>     \
  constexpr bool operator op(basic_fixed<W1, I1, S1, Q1, O1> a, basic_fixed<W2, I2, S2, Q2, O2> b) noexcept { \
    using A = basic_fixed<W1, I1, S1, Q1, O1>;                                                                \
    using B = basic_fixed<W2, I2, S2, Q2, O2>;                                                                \
    if constexpr (detail::aligns<A, B>()) {                                                                   \
      return detail::compare_aligned(a, b, [](auto x, auto y) { return x op y; });                            \
    } else {                                                                                                  \
      return compare(a, b) op 0;                                                                              \
    }                                                                                                         \
  }
FX_COMPARISON(==)
FX_COMPARISON(!=)
FX_COMPARISON(<)
FX_COMPARISON(<=)
FX_COMPARISON(>)
FX_COMPARISON(>=)
#undef FX_COMPARISON

// ---- accumulating a rounded step ----------------------------------------------------

// convert<T>(y + t), the accumulation every filter and integrator does. When T rounds by
// floor(v + k) for a fixed k (trn, rnd, rnd_min_inf), rounding commutes with adding y,
// which is on T's grid, so this rounds t onto the grid first: the step is one integer bit
// wider than T and the sum stays as narrow as T (on a 32-bit core, 32-bit arithmetic
// instead of 64). A step that saturates (|t| >= 2^I) leaves the sum out of T's range on the
// same side, so sat and sat_sym give the same result; other modes add exactly, as written.
template <class T, class X>
constexpr T add_rounded(T y, X t) noexcept {
  static_assert(is_fixed_v<T> && is_fixed_v<X>, "fx::add_rounded: fx types only");
  constexpr bool commutes =
      T::quantisation == q_mode::trn || T::quantisation == q_mode::rnd || T::quantisation == q_mode::rnd_min_inf;
  constexpr bool saturates = T::overflow == o_mode::sat || T::overflow == o_mode::sat_sym;
  if constexpr (commutes && saturates && T::is_signed && T::width < max_width_signed) {
    using Step = fixed<T::width + 1, T::iwidth + 1, T::quantisation, o_mode::sat>;
    return convert<T>(y + convert<Step>(t));
  } else {
    return convert<T>(y + t);
  }
}

// ---- moving the binary point --------------------------------------------------------

// x * 2^n and x / 2^n: the same bits, the binary point moved, nothing lost.
template <int N, int W, int I, bool S, q_mode Q, o_mode O>
constexpr basic_fixed<W, I + N, S, Q, O> shl(basic_fixed<W, I, S, Q, O> x) noexcept {
  return basic_fixed<W, I + N, S, Q, O>::from_raw(x.raw());
}
template <int N, int W, int I, bool S, q_mode Q, o_mode O>
constexpr basic_fixed<W, I - N, S, Q, O> shr(basic_fixed<W, I, S, Q, O> x) noexcept {
  return basic_fixed<W, I - N, S, Q, O>::from_raw(x.raw());
}

// ---- division -----------------------------------------------------------------------

// a / b rounded by Dst's quantisation mode, then Dst's overflow mode. Both operands, scaled
// to a common grid, must fit 62 bits (else a compile error), so that the quotient and its
// rounding carry stay inside 64 bits. Division by zero behaves like from_double of the IEEE
// quotient: x / 0 is +-inf (highest / lowest), 0 / 0 is NaN (0).
template <class Dst, class A, class B>
constexpr Dst div(A a, B b) noexcept {
  static_assert(is_fixed_v<Dst> && is_fixed_v<A> && is_fixed_v<B>, "fx::div: fx types only");
  // Quotient in Dst LSB units: (ra / rb) * 2^s.
  constexpr int s = B::fwidth - A::fwidth + Dst::fwidth;
  constexpr int sn = s > 0 ? s : 0;
  constexpr int sd = s < 0 ? -s : 0;
  static_assert(A::width + sn <= 62 && B::width + sd <= 62, "fx::div: the scaled operands need more than 62 bits");
  constexpr bool symmetric = Dst::is_signed && Dst::overflow == o_mode::sat_sym;
  const std::int64_t ra = a.raw();
  const std::int64_t rb = b.raw();
  if (rb == 0) {
    if (ra == 0) return Dst{};
    if (ra > 0) return Dst::highest();
    return symmetric ? Dst::from_raw(-Dst::max_raw) : Dst::lowest();
  }
  const std::int64_t n = ra * (std::int64_t{1} << sn);  // |n| < 2^62
  const std::int64_t d = rb * (std::int64_t{1} << sd);  // 0 < |d| < 2^62
  const bool negative = (n < 0) != (d < 0);
  const std::int64_t un = n < 0 ? -n : n;
  const std::int64_t ud = d < 0 ? -d : d;
  const std::int64_t q = un / ud;
  const std::int64_t rem = un % ud;
  const int half = rem < ud - rem ? -1 : (rem > ud - rem ? 1 : 0);  // rem/ud against 1/2
  // A negative quotient -(q + f) is (-q - 1) + (1 - f).
  const detail::split v = !negative  ? detail::split{q, rem == 0, half}
                          : rem == 0 ? detail::split{-q, true, -1}
                                     : detail::split{-q - 1, false, -half};
  return Dst::from_fitting_raw(
      detail::fit_raw<Dst::width, Dst::is_signed, Dst::overflow>(detail::round_split<Dst::quantisation>(v)));
}

}  // namespace fx
