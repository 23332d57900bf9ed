// An exact integer reference model of ap_fixed assignment, written independently of the
// library: values are integers on one fine grid (2^-kScaleBits), rounding uses integer
// division and remainders instead of shifts and masks, wrapping uses modular arithmetic.
// It covers formats whose values fit that grid with room to spare (|value| < 2^22,
// at most kScaleBits fractional bits), which is every format the exhaustive tests use.
#pragma once

#include <fixedpoint/fixed.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>

namespace ref {

inline constexpr int kScaleBits = 40;

struct format {
  int w;
  int i;
  bool s;
  fx::q_mode q;
  fx::o_mode o;
};

template <class T>
constexpr format format_of() {
  return format{T::width, T::iwidth, T::is_signed, T::quantisation, T::overflow};
}

constexpr std::int64_t ipow2(int e) { return std::int64_t{1} << e; }

// The exact value of raw in a format of width w and integer width i, on the grid
// 2^-scale_bits (which must be at least as fine as the format's LSB).
constexpr std::int64_t scaled(std::int64_t raw, int w, int i, int scale_bits = kScaleBits) {
  return raw * ipow2(scale_bits - (w - i));
}

// floor(a / b) for b > 0, by truncating division plus a correction.
constexpr std::int64_t floor_div(std::int64_t a, std::int64_t b) {
  std::int64_t q = a / b;
  if (a % b != 0 && a < 0) q -= 1;
  return q;
}

// The raw value format f takes for the exact value num / den destination LSBs (den > 0).
constexpr std::int64_t round_and_fit(std::int64_t num, std::int64_t den, const format& f) {
  const std::int64_t q = floor_div(num, den);
  const std::int64_t r = num - q * den;  // 0 <= r < den
  std::int64_t v = q;
  if (r != 0) {
    const bool neg = num < 0;
    const bool above = r > den - r, below = r < den - r;  // against half an LSB
    switch (f.q) {
      case fx::q_mode::trn: v = q; break;
      case fx::q_mode::trn_zero: v = neg ? q + 1 : q; break;
      case fx::q_mode::rnd: v = below ? q : q + 1; break;
      case fx::q_mode::rnd_zero: v = above ? q + 1 : (below ? q : (neg ? q + 1 : q)); break;
      case fx::q_mode::rnd_min_inf: v = above ? q + 1 : q; break;
      case fx::q_mode::rnd_inf: v = above ? q + 1 : (below ? q : (neg ? q : q + 1)); break;
      case fx::q_mode::rnd_conv: v = above ? q + 1 : (below ? q : (q % 2 == 0 ? q : q + 1)); break;
    }
  }
  const std::int64_t span = ipow2(f.w);
  const std::int64_t lo = f.s ? -ipow2(f.w - 1) : 0;
  const std::int64_t hi = f.s ? ipow2(f.w - 1) - 1 : span - 1;
  const bool over = v > hi, under = v < lo;
  switch (f.o) {
    case fx::o_mode::wrap: {
      std::int64_t m = (v - lo) % span;
      if (m < 0) m += span;
      return m + lo;
    }
    case fx::o_mode::sat: return over ? hi : (under ? lo : v);
    case fx::o_mode::sat_zero: return (over || under) ? 0 : v;
    case fx::o_mode::sat_sym: {
      const std::int64_t sym_lo = f.s ? -hi : 0;
      return v > hi ? hi : (v < sym_lo ? sym_lo : v);
    }
  }
  return v;
}

// The raw value format f takes for the exact value x on the grid 2^-scale_bits.
constexpr std::int64_t assign(std::int64_t x, const format& f, int scale_bits = kScaleBits) {
  return round_and_fit(x, ipow2(scale_bits - (f.w - f.i)), f);
}

inline const char* name(fx::q_mode q) {
  switch (q) {
    case fx::q_mode::trn: return "trn";
    case fx::q_mode::trn_zero: return "trn_zero";
    case fx::q_mode::rnd: return "rnd";
    case fx::q_mode::rnd_zero: return "rnd_zero";
    case fx::q_mode::rnd_min_inf: return "rnd_min_inf";
    case fx::q_mode::rnd_inf: return "rnd_inf";
    case fx::q_mode::rnd_conv: return "rnd_conv";
  }
  return "?";
}
inline const char* name(fx::o_mode o) {
  switch (o) {
    case fx::o_mode::wrap: return "wrap";
    case fx::o_mode::sat: return "sat";
    case fx::o_mode::sat_zero: return "sat_zero";
    case fx::o_mode::sat_sym: return "sat_sym";
  }
  return "?";
}

inline std::string describe(const format& f) {
  return std::string(f.s ? "fixed<" : "ufixed<") + std::to_string(f.w) + "," + std::to_string(f.i) + "," + name(f.q) +
         "," + name(f.o) + ">";
}

// Every quantisation and overflow mode, for tests that sweep all 28 combinations.
inline constexpr fx::q_mode kAllQ[] = {fx::q_mode::trn,      fx::q_mode::trn_zero,    fx::q_mode::rnd,
                                       fx::q_mode::rnd_zero, fx::q_mode::rnd_min_inf, fx::q_mode::rnd_inf,
                                       fx::q_mode::rnd_conv};
inline constexpr fx::o_mode kAllO[] = {fx::o_mode::wrap, fx::o_mode::sat, fx::o_mode::sat_zero, fx::o_mode::sat_sym};

// Calls fn.template operator()<Q, O>() for all 7 x 4 modes.
template <class Fn, std::size_t... Qi, std::size_t... Oi>
void for_all_modes_impl(Fn& fn, std::index_sequence<Qi...>, std::index_sequence<Oi...> oi) {
  auto per_q = [&](auto qc) { (fn.template operator()<kAllQ[decltype(qc)::value], kAllO[Oi]>(), ...); };
  (per_q(std::integral_constant<std::size_t, Qi>{}), ...);
  (void)oi;
}
template <class Fn>
void for_all_modes(Fn&& fn) {
  for_all_modes_impl(fn, std::make_index_sequence<7>{}, std::make_index_sequence<4>{});
}

}  // namespace ref
