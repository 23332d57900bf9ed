// Nothing in the fast loop overflows unintentionally. Each stage is compared over its full
// input range (every ADC code, the extreme values of every signal, the extreme gains) with
// the same formula evaluated in double, which is exact for these widths (every product
// and sum below has at most 52 significant bits), rounded and saturated only where the
// signal table says. A wrap anywhere would show as a difference of about 2^W LSB.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fastloop/fast_loop.hpp"

namespace stewart::fastloop {
namespace {

template <class T>
double lsb() {
  return T::epsilon().to_double();
}

// Round to T's grid as T's mode does (rnd: ties up; rnd_conv: ties to even; trn: floor),
// then saturate to T's range.
template <class T>
double model_convert(double v) {
  const double q = v / lsb<T>();
  double r = 0.0;
  if constexpr (T::quantisation == fx::q_mode::rnd) {
    r = std::floor(q + 0.5);
  } else if constexpr (T::quantisation == fx::q_mode::rnd_conv) {
    r = std::nearbyint(q);  // default rounding mode: ties to even
  } else {
    r = std::floor(q);
  }
  r *= lsb<T>();
  return std::fmin(T::highest().to_double(), std::fmax(T::lowest().to_double(), r));
}

template <class T>
std::vector<T> extremes() {
  std::vector<T> v = {T::lowest(),  fx::convert<T>(T::lowest() + T::epsilon()),  T{},
                      T::epsilon(), fx::convert<T>(T::highest() - T::epsilon()), T::highest()};
  if (T::is_signed) v.push_back(fx::convert<T>(T{} - T::epsilon()));
  // And a spread of values in between.
  for (int k = 1; k < 16; ++k) {
    v.push_back(T::from_raw(T::min_raw + (T::max_raw - T::min_raw) / 16 * k));
  }
  return v;
}

TEST(FastLoopRanges, CalibrateEveryCodeEveryOffsetExtremeGains) {
  std::uint64_t checks = 0;
  const CalGain gains[] = {CalGain{}, CalGain::epsilon(), kFastConfig.cal.gain[0], CalGain::highest()};
  for (int offset = 0; offset <= 4095; offset += 91) {
    for (const CalGain g : gains) {
      for (int code = 0; code <= 4095; ++code) {
        const double want = model_convert<Position>((code - offset) * g.to_double());
        const Position got = calibrate(static_cast<std::uint16_t>(code), fx::from_int<AdcCode>(offset), g);
        if (got.to_double() != want) {
          FAIL() << "code " << code << " offset " << offset << " gain " << g.raw();
        }
        ++checks;
      }
    }
  }
  EXPECT_GE(checks, 4096U * 46U * 4U);
}

TEST(FastLoopRanges, FiltersAtEveryExtreme) {
  const FilterCoef alphas[] = {FilterCoef{}, FilterCoef::epsilon(), kFastConfig.position_alpha,
                               kFastConfig.velocity_alpha, FilterCoef::highest()};
  for (const FilterCoef a : alphas) {
    for (const Position y : extremes<Position>()) {
      for (const Position x : extremes<Position>()) {
        const Position got = low_pass(y, x, a);
        const double want = model_convert<Position>(y.to_double() + a.to_double() * (x.to_double() - y.to_double()));
        ASSERT_EQ(got.to_double(), want) << y.raw() << " " << x.raw() << " " << a.raw();
        // A low-pass never leaves the interval between its state and its input.
        ASSERT_GE(got, (x < y ? x : y));
        ASSERT_LE(got, (x < y ? y : x));
      }
    }
    for (const Velocity y : extremes<Velocity>()) {
      for (const Velocity x : extremes<Velocity>()) {
        const Velocity got = low_pass(y, x, a);
        const double want = model_convert<Velocity>(y.to_double() + a.to_double() * (x.to_double() - y.to_double()));
        ASSERT_EQ(got.to_double(), want);
      }
    }
  }
}

TEST(FastLoopRanges, DifferentiateSaturatesInsteadOfWrapping) {
  const TickRate rates[] = {TickRate{}, fx::from_int<TickRate>(1), kFastConfig.tick_rate, TickRate::highest()};
  for (const TickRate r : rates) {
    for (const Position p : extremes<Position>()) {
      for (const Position q : extremes<Position>()) {
        const double want = model_convert<Velocity>((p.to_double() - q.to_double()) * r.to_double());
        ASSERT_EQ(differentiate(p, q, r).to_double(), want);
      }
    }
  }
}

TEST(FastLoopRanges, InterpolateAtEveryWeightAndExtreme) {
  std::vector<Weight> weights(std::begin(kFastConfig.weight), std::end(kFastConfig.weight));
  weights.push_back(Weight::highest());
  weights.push_back(Weight::epsilon());
  for (const Weight w : weights) {
    for (const Position a : extremes<Position>()) {
      for (const Position b : extremes<Position>()) {
        const double want = model_convert<Position>(b.to_double() - (b.to_double() - a.to_double()) * w.to_double());
        ASSERT_EQ(interpolate(a, b, w).to_double(), want);
      }
    }
  }
  for (const Position a : extremes<Position>()) {
    for (const Position b : extremes<Position>()) {
      ASSERT_EQ(interpolate(a, b, kFastConfig.weight[0]).raw(), a.raw());
      ASSERT_EQ(interpolate(a, b, kFastConfig.weight[kInterpolationTicks]).raw(), b.raw());
    }
  }
}

// A whole step from a state at the extremes, with the most aggressive gains the formats
// allow, against the step written out in double.
struct ModelChannel {
  double duty;
  double integ;
};

TEST(FastLoopRanges, WholeStepWithExtremeGainsSetpointsAndEveryCode) {
  FastConfig cfg = kFastConfig;
  cfg.kp = Kp::highest();
  cfg.ki = Ki::highest();
  cfg.kv = Kv::highest();
  cfg.duty_limit = Duty::highest();
  cfg.duty_slew = Duty::highest();
  cfg.tracking_ticks = 0xFFFF;
  cfg.stale_ticks = 0xFFFF;
  const Position targets[] = {Position::lowest(), Position{}, fx::from_double<Position>(0.1), Position::highest()};
  const Velocity rates[] = {Velocity::lowest(), Velocity{}, Velocity::highest()};
  const Duty ffs[] = {Duty::lowest(), Duty{}, Duty::highest()};
  const Integ integs[] = {Integ::lowest(), Integ{}, Integ::highest()};
  std::uint64_t checks = 0;
  for (int code = static_cast<int>(cfg.open_low.raw()) + 1; code < cfg.open_high.raw(); code += 7) {
    for (const Position target : targets) {
      for (const Velocity rate : rates) {
        for (const Duty ff : ffs) {
          for (const Integ integ0 : integs) {
            FastState s = initial_fast_state();
            FastInputs in{};
            for (auto& a : in.adc_code) a = static_cast<std::uint16_t>(code);
            fast_step(cfg, s, in);  // primes at this code
            // Put the extremes into the state the step starts from.
            for (ChannelState& ch : s.ch) {
              ch.pi.integ = integ0;
              ch.velocity = Velocity::lowest();
              ch.duty = Duty{};
            }
            const ChannelState before = s.ch[0];
            in.run = true;
            in.has_setpoint = true;
            for (int i = 0; i < kChannels; ++i) {
              in.setpoint.target[i] = target;
              in.setpoint.rate[i] = rate;
              in.setpoint.duty_ff[i] = ff;
            }
            const FastOutputs o = fast_step(cfg, s, in);
            // The model of channel 0.
            const double stroke =
                model_convert<Position>((code - cfg.cal.offset[0].to_double()) * cfg.cal.gain[0].to_double());
            const double p = model_convert<Position>(
                before.position.to_double() + cfg.position_alpha.to_double() * (stroke - before.position.to_double()));
            const double v_raw = model_convert<Velocity>((p - before.position.to_double()) * cfg.tick_rate.to_double());
            const double v = model_convert<Velocity>(
                before.velocity.to_double() + cfg.velocity_alpha.to_double() * (v_raw - before.velocity.to_double()));
            const double w = cfg.weight[1].to_double();
            const double r_raw =
                model_convert<Position>(target.to_double() - (target.to_double() - before.reference.to_double()) * w);
            const double r = std::fmin(cfg.soft_max.to_double(), std::fmax(cfg.soft_min.to_double(), r_raw));
            const double e = model_convert<Position>(r - p);
            const double ffd = model_convert<Duty>(ff.to_double() + cfg.kv.to_double() * (rate.to_double() - v));
            double hi = cfg.duty_limit.to_double();
            double lo = -cfg.duty_limit.to_double();
            if (p >= cfg.soft_max.to_double()) hi = 0.0;
            if (p <= cfg.soft_min.to_double()) lo = 0.0;
            const double u_unsat = cfg.kp.to_double() * e + integ0.to_double() + ffd;
            // A setpoint at rest with the leg inside the hold band: zero duty, limited (the
            // screw holds the leg), and the integrator left alone.
            const bool hold = rate.raw() == 0 && std::fabs(e) <= cfg.hold_enter.to_double();
            const double held = std::fmin(hi, std::fmax(lo, 0.0));
            const double u = hold ? held : u_unsat > hi ? hi : (u_unsat < lo ? lo : model_convert<Duty>(u_unsat));
            ASSERT_EQ(o.position[0].to_double(), p) << code;
            ASSERT_EQ(o.velocity[0].to_double(), v) << code;
            ASSERT_EQ(o.reference[0].to_double(), r) << code;
            ASSERT_EQ(o.duty[0].to_double(), u)
                << "code " << code << " target " << target.raw() << " rate " << rate.raw() << " ff " << ff.raw()
                << " integ " << integ0.raw() << " e " << e << " ffd " << ffd;
            const bool winding = (u_unsat > hi && e > 0) || (u_unsat < lo && e < 0);
            const double integ =
                winding || hold
                    ? integ0.to_double()
                    : std::fmin(cfg.duty_limit.to_double(),
                                std::fmax(-cfg.duty_limit.to_double(),
                                          model_convert<Integ>(integ0.to_double() + cfg.ki.to_double() * e)));
            ASSERT_EQ(s.ch[0].pi.integ.to_double(), integ) << code;
            ++checks;
          }
        }
      }
    }
  }
  EXPECT_GT(checks, 50000U);
}

// ---- the signal table --------------------------------------------------------------------

// Integers as integers, everything else to three significant digits.
std::string number(double v) {
  char buf[32];
  if (v == std::floor(v) && std::fabs(v) < 1e6) {
    std::snprintf(buf, sizeof buf, "%.0f", v);
  } else {
    std::snprintf(buf, sizeof buf, "%.3g", v);
  }
  return buf;
}

// The row of signals.hpp's comment table for one signal: the range is the closed range of
// representable values (the top one an LSB below the power of two, shown as that power
// when the LSB is below the three digits shown).
std::string format_row(const SignalInfo& s) {
  const double lsb_v = std::ldexp(1.0, s.iwidth - s.width);
  const double lo = s.is_signed ? -std::ldexp(1.0, s.iwidth - 1) : 0.0;
  const double top = s.is_signed ? std::ldexp(1.0, s.iwidth - 1) : std::ldexp(1.0, s.iwidth);
  const double hi = lsb_v >= 1.0 ? top - lsb_v : top;
  return "| " + std::string(s.name) + " | " + s.type + " | " + number(lo) + " .. " + number(hi) + " | " +
         number(lsb_v) + " | " + s.unit + " |";
}

TEST(FastLoopSignals, TableMatchesTheTypesAndEverySignalSaturates) {
  for (const SignalInfo& s : kSignals) {
    EXPECT_TRUE(s.saturates) << s.name;
    // The type column spells the width, integer bits and signedness.
    char spelled[64];
    std::snprintf(spelled, sizeof spelled, "%s<%d,%d>", s.is_signed ? "fixed" : "ufixed", s.width, s.iwidth);
    EXPECT_EQ(std::string(s.type).rfind(spelled, 0), 0U) << s.name << ": " << s.type << " vs " << spelled;
  }
}

// Runs of spaces as one, none leading: the table's column padding does not count.
std::string squeeze(const std::string& text) {
  std::string out;
  bool space = false;
  for (char ch : text) {
    if (ch == ' ') {
      space = true;
      continue;
    }
    if (space && !out.empty()) out += ' ';
    space = false;
    out += ch;
  }
  return out;
}

TEST(FastLoopSignals, HeaderCommentTableIsTheDataTable) {
  std::ifstream f(STEWART_SOURCE_DIR "/firmware/fastloop/signals.hpp");
  ASSERT_TRUE(f.good());
  std::stringstream text;
  text << f.rdbuf();
  std::string normalised;
  for (std::string line; std::getline(text, line);) {
    if (line.rfind("// |", 0) == 0) normalised += squeeze(line.substr(3)) + "\n";
  }
  for (const SignalInfo& s : kSignals) {
    const std::string want = format_row(s);
    EXPECT_NE(normalised.find(squeeze(want) + "\n"), std::string::npos)
        << "signals.hpp's comment table lacks the row\n  " << want;
  }
}

}  // namespace
}  // namespace stewart::fastloop
