#include "fastloop/pi_trace.hpp"

#include <fixedpoint/control.hpp>

#include "protocol/crc32.hpp"
#include "protocol/text_writer.hpp"

namespace stewart::fastloop {
namespace {

// Formats of an actuator-loop-sized PI: error and output in Q1.15 (stroke fraction, duty),
// a Q2.30 saturating integrator, 16-bit gains.
using Err = fx::fixed<16, 1, fx::q_mode::rnd_conv, fx::o_mode::sat>;
using Out = fx::fixed<16, 1, fx::q_mode::rnd_conv, fx::o_mode::sat>;
using Integ = fx::fixed<32, 2, fx::q_mode::trn, fx::o_mode::sat>;
using WideErr = fx::fixed<32, 17>;  // the same grid as Err, room for any source value
using Kp = fx::ufixed<16, 6>;
using Ki = fx::ufixed<16, 0>;
using Kb = fx::ufixed<16, 0>;
using PiClamp = fx::pi<Err, Out, Integ, Kp, Ki, fx::anti_windup::clamping, Kb>;
using PiBack = fx::pi<Err, Out, Integ, Kp, Ki, fx::anti_windup::back_calculation, Kb>;

// Test-signal constants (not platform parameters): phases of the input sequence and the
// raw values of the gains, chosen so that every phase reaches the limits at some point.
constexpr std::uint32_t kPhaseSteps = 300'000U;
constexpr std::uint32_t kStepPeriod = 4'000U;      // square wave half period, steps
constexpr std::uint32_t kResetPeriod = 50'000U;    // a bumpless reset this often
constexpr std::int32_t kStepAmplitudeRaw = 6'000;  // 0.18 in Q1.15
constexpr std::int32_t kSaturatingRaw = 30'000;    // 0.92, beyond the plant's stroke
constexpr int kSineShift = 10;                     // Minsky circle, period ~ 2 pi 2^10 steps
constexpr std::int32_t kSineAmplitudeRaw = 20'000;
constexpr std::uint32_t kNoiseMask = 0x3FU;      // +-32 LSB of measurement noise
constexpr int kPlantShift = 6;                   // plant gain 1/64 per step
constexpr std::int64_t kPlantLimitRaw = 24'000;  // plant stroke +-0.73
constexpr std::int64_t kKpRaw = 2'560;           // 2.5
constexpr std::int64_t kKiRaw = 655;             // 0.01 per step
constexpr std::int64_t kKbRaw = 6'554;           // 0.1 per step
constexpr std::int64_t kOutLimitRaw = 29'491;    // +-0.9 duty

std::uint32_t xorshift32(std::uint32_t& s) noexcept {
  s ^= s << 13;
  s ^= s >> 17;
  s ^= s << 5;
  return s;
}

// The reference at step k: one of four phases.
struct Reference {
  std::int32_t sin_x = kSineAmplitudeRaw;
  std::int32_t sin_y = 0;

  std::int64_t next(std::uint32_t k) noexcept {
    const std::uint32_t phase = (k / kPhaseSteps) % 4U;
    const std::uint32_t t = k % kPhaseSteps;
    switch (phase) {
      case 0:  // steps
        return ((t / kStepPeriod) % 2U == 0U) ? kStepAmplitudeRaw : -kStepAmplitudeRaw;
      case 1:  // a triangle over most of the range, slow enough to track
        return static_cast<std::int64_t>(t % 40'000U < 20'000U ? t % 20'000U : 20'000U - t % 20'000U) - 10'000;
      case 2:  // far beyond what the plant can reach: long saturation, then back
        return (t < kPhaseSteps / 2U) ? kSaturatingRaw : -kSaturatingRaw / 8;
      default:  // sine (integer-only circle generator: same bits everywhere)
        sin_x -= sin_y / (1 << kSineShift);
        sin_y += sin_x / (1 << kSineShift);
        return sin_x;
    }
  }
};

// A leg as an integrator with a stroke limit, y += u / 2^kPlantShift (Q1.15 units), so
// the loop closes and the controllers spend time both tracking and saturated.
struct Plant {
  std::int64_t y = 0;
  void apply(std::int64_t u_raw) noexcept {
    y += u_raw / (std::int64_t{1} << kPlantShift);
    if (y > kPlantLimitRaw) y = kPlantLimitRaw;
    if (y < -kPlantLimitRaw) y = -kPlantLimitRaw;
  }
};

template <class Pi>
constexpr typename Pi::gains trace_gains() noexcept {
  return typename Pi::gains{Kp::from_raw(kKpRaw), Ki::from_raw(kKiRaw), Kb::from_raw(kKbRaw),
                            Out::from_raw(-kOutLimitRaw), Out::from_raw(kOutLimitRaw)};
}

}  // namespace

PiTrace run_pi_trace(std::uint32_t steps) noexcept {
  constexpr PiClamp::gains g_clamp = trace_gains<PiClamp>();
  constexpr PiBack::gains g_back = trace_gains<PiBack>();
  PiClamp::state s_clamp{};
  PiBack::state s_back{};
  Reference reference;
  Plant plant_clamp;
  Plant plant_back;
  std::uint32_t noise = 0x2545F491U;
  protocol::Crc32 crc;
  PiTrace trace{0U, 0U, 0U};
  Out last_clamp{};
  Out last_back{};
  for (std::uint32_t k = 0; k < steps; ++k) {
    const std::int64_t r = reference.next(k);
    const std::int64_t n =
        static_cast<std::int64_t>(xorshift32(noise) & kNoiseMask) - static_cast<std::int64_t>(kNoiseMask / 2U);
    // Errors saturate into Q1.15, as the fast loop's error computation will.
    const Err e_clamp = fx::convert<Err>(WideErr::from_raw(r - plant_clamp.y + n));
    const Err e_back = fx::convert<Err>(WideErr::from_raw(r - plant_back.y + n));
    const Out ff = Out::from_raw(static_cast<std::int64_t>(k % 2048U) - 1024);
    if (k % kResetPeriod == kResetPeriod - 1U) {
      PiClamp::reset(g_clamp, s_clamp, e_clamp, ff, last_clamp);
      PiBack::reset(g_back, s_back, e_back, ff, last_back);
    }
    const PiClamp::output a = PiClamp::step(g_clamp, s_clamp, e_clamp, ff);
    const PiBack::output b = PiBack::step(g_back, s_back, e_back, ff);
    plant_clamp.apply(a.u.raw());
    plant_back.apply(b.u.raw());
    last_clamp = a.u;
    last_back = b.u;
    crc.add_u32(static_cast<std::uint32_t>(a.u.raw() & 0xFFFF));
    crc.add_u32(static_cast<std::uint32_t>(s_clamp.integ.raw() & 0xFFFFFFFF));
    crc.add_u32(static_cast<std::uint32_t>(b.u.raw() & 0xFFFF));
    crc.add_u32(static_cast<std::uint32_t>(s_back.integ.raw() & 0xFFFFFFFF));
    if (a.saturated_high || a.saturated_low || b.saturated_high || b.saturated_low) {
      ++trace.saturated_steps;
    }
    ++trace.steps;
  }
  trace.crc32 = crc.value();
  return trace;
}

std::size_t format_pi_trace_report(const PiTrace& trace, std::uint32_t golden_crc32, char* out,
                                   std::size_t size) noexcept {
  protocol::TextWriter w(out, size);
  w.text("pi_trace steps=").decimal(trace.steps).text(" crc32=").hex32(trace.crc32);
  w.text(" golden=").hex32(golden_crc32);
  w.text(trace.crc32 == golden_crc32 ? " selftest=pass\n" : " selftest=FAIL\n");
  return w.finish();
}

}  // namespace stewart::fastloop
