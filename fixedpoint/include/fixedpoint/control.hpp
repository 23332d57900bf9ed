// Control blocks in fixed point, the pieces the 1 kHz actuator loop is built from.
//
// Every block is a pure function of its inputs and an explicit state; every rounding and
// saturation point is a named fx::convert into a format the caller chose, so the same
// blocks can be written in HDL and checked bit for bit.
#pragma once

#include <fixedpoint/fixed.hpp>

namespace fx {

// x limited to [lo, hi]. If lo > hi the band is empty and lo wins, so a misconfigured
// limit pair fails towards the lower limit instead of producing something in between.
template <class T>
constexpr T clamp(T x, T lo, T hi) noexcept {
  static_assert(is_fixed_v<T>, "fx::clamp: fx types only");
  if (x > hi) x = hi;
  if (x < lo) x = lo;
  return x;
}

// Move from `prev` towards `target` by at most `max_step` (a non-negative amount). The
// step's grid must be no finer than T's, so the result is exact and never overshoots.
template <class T, class S>
constexpr T rate_limit(T target, T prev, S max_step) noexcept {
  static_assert(is_fixed_v<T> && is_fixed_v<S>, "fx::rate_limit: fx types only");
  static_assert(S::fwidth <= T::fwidth, "fx::rate_limit: max_step finer than the signal");
  if (max_step.raw() < 0) return prev;
  if (target > prev + max_step) return convert<T>(prev + max_step);
  if (target < prev - max_step) return convert<T>(prev - max_step);
  return target;
}

enum class anti_windup {
  clamping,          // conditional integration: hold the integrator while the output is
                     // saturated and the error would drive it further in
  back_calculation,  // bleed the integrator by kb * (u_sat - u_unsat) every step
};

// u = kp e + i + ff, limited to [out_min, out_max]; i += ki e (ki is Ki * dt per step).
// The integrator is updated after the output is formed (forward Euler), so a step's output
// depends on the errors of earlier steps only through i.
//
// Internal widths are the template parameters: Err (error), Out (output, saturating),
// Integ (integrator, saturating), Kp / Ki / Kb (gains). The only rounding points are the
// conversions into Out and Integ, done with their modes; products and sums are exact.
template <class Err, class Out, class Integ, class Kp, class Ki, anti_windup AW = anti_windup::clamping, class Kb = Ki>
struct pi {
  static_assert(Out::overflow != o_mode::wrap && Integ::overflow != o_mode::wrap,
                "fx::pi: output and integrator must saturate, not wrap");
  static_assert(Integ::fwidth >= Out::fwidth && Integ::iwidth >= Out::iwidth && (Integ::is_signed || !Out::is_signed),
                "fx::pi: the integrator must hold every output value exactly");

  struct gains {
    Kp kp;
    Ki ki;  // integral gain times the step period
    Kb kb;  // back-calculation gain per step (Ts / Tt); unused by clamping
    Out out_min;
    Out out_max;
  };
  struct state {
    Integ integ;
  };
  struct output {
    Out u;
    bool saturated_high;  // the unclamped sum was above out_max
    bool saturated_low;   // the unclamped sum was below out_min
  };

  static constexpr output step(const gains& g, state& s, Err e, Out ff) noexcept {
    return step(g, s, e, ff, g.out_min, g.out_max);
  }

  // The same with this step's output band [lo, hi], which must lie inside [out_min,
  // out_max] with lo <= hi: limits that move from step to step (a slew limit, a stroke
  // end) bound the output and stop the integration like the fixed ones, while the
  // integrator itself stays bounded by the fixed range, so a narrow band never squeezes it.
  static constexpr output step(const gains& g, state& s, Err e, Out ff, Out lo, Out hi) noexcept {
    // Exact. The integrator and the feed-forward are summed first: both are narrow, so
    // their sum is too, and only one addition needs the product's width.
    const auto u_unsat = g.kp * e + (s.integ + ff);
    const bool high = u_unsat > hi;
    const bool low = u_unsat < lo;
    const Out u = high ? hi : (low ? lo : convert<Out>(u_unsat));
    if constexpr (AW == anti_windup::clamping) {
      const bool winding = (high && e.raw() > 0) || (low && e.raw() < 0);
      if (!winding) s.integ = limit(g, add_rounded(s.integ, g.ki * e));
    } else {
      // u - u_unsat is the amount the clamp removed; quantised onto the integrator's grid
      // before the gain so the product stays narrow.
      const Integ excess = convert<Integ>(u - u_unsat);
      s.integ = convert<Integ>(s.integ + g.ki * e + g.kb * excess);
    }
    return output{u, high, low};
  }

  // Bumpless transfer: choose the integrator so that the next step, with the same error
  // and feed-forward, outputs `u_now` (to within one integrator LSB when kp * e is finer
  // than the integrator's grid).
  static constexpr void reset(const gains& g, state& s, Err e, Out ff, Out u_now) noexcept {
    s.integ = limit(g, convert<Integ>(u_now - g.kp * e - ff));
  }

 private:
  // With clamping the integrator alone never exceeds the output range, so after a long
  // saturation it is at most one output span away from useful.
  static constexpr Integ limit(const gains& g, Integ i) noexcept {
    if constexpr (AW == anti_windup::clamping) {
      return clamp(i, convert<Integ>(g.out_min), convert<Integ>(g.out_max));
    } else {
      return i;
    }
  }
};

}  // namespace fx
