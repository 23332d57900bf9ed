// The fast loop in the fabric (bsp/zynq/pl/pl_fastloop.v) against the C++ it comes from,
// bit for bit, under Verilator:
//   1. every tick of tests/golden/fastloop_vectors.txt through the RTL: every output of
//      every tick compared with the file and with fast_step_built_in run alongside;
//   2. a random walk (default 10^6 ticks): six crude legs closed around the RTL's duties,
//      with noise, invalid codes, runs, stops, fault clears, setpoints anywhere in and
//      beyond the stroke, and the run-time tuning changed at random over its whole range;
//      every output of every tick compared with fast_step_built_in on the same inputs.
// Prints "N passed, N failed" (one check per compared tick), the ticks and values
// compared, and the RTL's latency from start to done in clocks; exits non-zero on any
// failure.
//   pl_fastloop_tb VECTORS_FILE [RANDOM_TICKS]
#include <cinttypes>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "fastloop/fast_loop.hpp"
#include "golden/fastloop_vector_file.hpp"
#include "rtl/pl_fastloop_model.hpp"

namespace {

using namespace stewart::fastloop;
using Rtl = stewart::sim::PlFastLoop;

struct Counts {
  long passed = 0, failed = 0, values = 0;
  int reported = 0;
  // Coverage of the random walk: channel-ticks (or ticks) in which the C++ step took each
  // path. A path the walk never reaches is a failure: its bits would be unchecked.
  long invalid = 0, open_pot = 0, tracking = 0, stale = 0, saturated = 0, soft_limited = 0, holding = 0, unprimed = 0,
       driven = 0, faulted = 0;
};

int popcount6(unsigned v) { return __builtin_popcount(v & 0x3FU); }

void cover(Counts& n, const FastOutputs& o) {
  n.invalid += popcount6(o.invalid_code);
  n.open_pot += o.open_pot != 0U;
  n.tracking += o.tracking != 0U;
  n.stale += o.stale_setpoint;
  n.saturated += popcount6(o.saturated);
  n.soft_limited += popcount6(o.soft_limited);
  n.holding += popcount6(o.holding);
  n.unprimed += 6 - popcount6(o.primed);
  for (const Duty& d : o.duty) n.driven += d.raw() != 0;
  n.faulted += o.fault();
}

// Every output of a tick; reports the first few differences.
void compare(Counts& n, const char* what, long tick, const FastOutputs& want, const FastOutputs& got) {
  bool ok = true;
  const auto eq = [&](const char* name, int i, std::int64_t a, std::int64_t b) {
    ++n.values;
    if (a == b) return;
    ok = false;
    if (n.reported < 10) {
      ++n.reported;
      std::printf("FAIL %s tick %ld: %s[%d] C++ %" PRId64 " RTL %" PRId64 "\n", what, tick, name, i, a, b);
    }
  };
  for (int i = 0; i < kChannels; ++i) {
    eq("duty", i, want.duty[i].raw(), got.duty[i].raw());
    eq("position", i, want.position[i].raw(), got.position[i].raw());
    eq("velocity", i, want.velocity[i].raw(), got.velocity[i].raw());
    eq("reference", i, want.reference[i].raw(), got.reference[i].raw());
  }
  eq("invalid_code", 0, want.invalid_code, got.invalid_code);
  eq("open_pot", 0, want.open_pot, got.open_pot);
  eq("tracking", 0, want.tracking, got.tracking);
  eq("stale_setpoint", 0, want.stale_setpoint, got.stale_setpoint);
  eq("saturated", 0, want.saturated, got.saturated);
  eq("soft_limited", 0, want.soft_limited, got.soft_limited);
  eq("primed", 0, want.primed, got.primed);
  eq("holding", 0, want.holding, got.holding);
  if (ok)
    ++n.passed;
  else
    ++n.failed;
}

// Part 1: the golden vectors, with kFastConfig's tuning (what the file was written with).
bool replay_vectors(const char* path, Counts& n, long& ticks, int& max_clocks) {
  stewart::golden::FastVectorReader reader(path);
  if (!reader.opened()) {
    std::printf("FAIL %s\n", reader.what());
    return false;
  }
  Rtl rtl(0x1A2B3C);  // random power-up contents: reset and the masks must cover them
  const Tuning tune = tuning_of(kFastConfig);
  rtl.set_tuning(tune);
  FastState s = initial_fast_state();
  int scenario = -1;
  stewart::golden::FastVector v;
  for (;;) {
    const auto next = reader.next(v);
    if (next == stewart::golden::FastVectorReader::Next::kEnd) break;
    if (next == stewart::golden::FastVectorReader::Next::kMalformed) {
      std::printf("FAIL %s\n", reader.what());
      return false;
    }
    if (v.scenario != scenario) {  // each scenario starts from the initial state
      scenario = v.scenario;
      s = initial_fast_state();
      rtl.reset();
    }
    FastInputs in = v.in;
    in.run = v.run;
    if (v.clear) clear_fast_faults(s);
    FastOutputs cpp{};
    fast_step_built_in(s, in.adc_code, in, cpp);
    FastOutputs hw{};
    const int clocks = rtl.step(in.adc_code, in, v.clear, hw);
    if (clocks > max_clocks) max_clocks = clocks;
    compare(n, "vectors (file)", ticks, v.out, hw);
    compare(n, "vectors (C++)", ticks, cpp, hw);
    ++ticks;
  }
  return ticks > 0;
}

// ---- part 2: the random walk -------------------------------------------------------------

struct Rng {
  std::uint64_t s;
  std::uint32_t next() {  // xorshift64*
    s ^= s >> 12;
    s ^= s << 25;
    s ^= s >> 27;
    return static_cast<std::uint32_t>((s * 0x2545F4914F6CDD1DULL) >> 32);
  }
  int below(int n) { return static_cast<int>(next() % static_cast<std::uint32_t>(n)); }
  bool chance(int per_thousand) { return below(1000) < per_thousand; }
  std::int64_t range(std::int64_t lo, std::int64_t hi) {  // inclusive
    const std::uint64_t span = static_cast<std::uint64_t>(hi - lo) + 1U;
    const std::uint64_t r = (std::uint64_t{next()} << 32) | next();
    return lo + static_cast<std::int64_t>(r % span);
  }
};

template <class T>
T any(Rng& r) {
  return T::from_raw(r.range(T::min_raw, T::max_raw));
}

// A tuning from the whole of each format, now and then the nominal one; the kinds of
// value that steer the step (soft band inside the stroke, hold bands of either order,
// short tracking times) come often enough to reach every branch.
Tuning random_tuning(Rng& r) {
  Tuning t = tuning_of(kFastConfig);
  if (r.chance(200)) return t;
  for (int i = 0; i < kChannels; ++i) {
    if (r.chance(300)) t.cal.offset[i] = any<AdcCode>(r);
    if (r.chance(300)) t.cal.gain[i] = any<CalGain>(r);
  }
  const bool wild = r.chance(300);
  if (wild || r.chance(300)) t.position_alpha = any<FilterCoef>(r);
  if (wild || r.chance(300)) t.velocity_alpha = any<FilterCoef>(r);
  if (wild || r.chance(400)) t.kp = any<Kp>(r);
  if (wild || r.chance(400)) t.ki = any<Ki>(r);
  const auto pos = [&](double lo_m, double hi_m) {
    return fx::from_double<Position>(lo_m + (hi_m - lo_m) * (r.next() / 4294967296.0));
  };
  if (r.chance(300)) t.hold_enter = wild ? any<Position>(r) : pos(0.0, 0.002);
  if (r.chance(300)) t.hold_leave = wild ? any<Position>(r) : pos(0.0, 0.004);
  if (r.chance(300)) t.soft_min = wild ? any<Position>(r) : pos(-0.01, 0.1);
  if (r.chance(300)) t.soft_max = wild ? any<Position>(r) : pos(0.1, 0.21);
  if (r.chance(300)) t.tracking_limit = wild ? any<Position>(r) : pos(0.0, 0.02);
  if (r.chance(300)) t.stall_duty = wild ? any<Duty>(r) : fx::from_double<Duty>(r.next() / 4294967296.0);
  t.stall_duty_neg = r.chance(900) ? fx::convert<Duty>(-t.stall_duty) : any<Duty>(r);
  if (r.chance(300)) t.stall_travel = wild ? any<Position>(r) : pos(0.0, 0.002);
  if (r.chance(300)) t.tracking_ticks = static_cast<std::uint16_t>(r.chance(500) ? r.range(0, 300) : r.range(0, 65535));
  derive_negatives(t);  // as the firmware's Tuning always has them (the fabric has no such registers)
  return t;
}

struct WalkLeg {
  double x_m = 0.1;
  double speed_m_s = 0.036;  // at full duty
  bool jammed = false;
};

bool random_walk(long ticks_wanted, std::uint64_t seed, Counts& n, long& ticks, int& max_clocks) {
  Rng r{seed};
  Rtl rtl(0x4D5E6F);
  Tuning tune = tuning_of(kFastConfig);
  rtl.set_tuning(tune);
  FastState s = initial_fast_state();
  retune(s, tune);
  WalkLeg legs[kChannels];
  FastOutputs last{};
  bool run = false;
  int noise = 1;
  Setpoint sp{};
  long quiet = 0;  // ticks left without any setpoint (a slow loop that stopped)
  for (long k = 0; k < ticks_wanted; ++k) {
    // Episodes: now and then a fresh start, new tuning, a stop or a run, a fault clear.
    if (r.chance(1)) {
      s = initial_fast_state();
      retune(s, tune);
      rtl.reset();
    }
    if (r.chance(2)) {
      tune = random_tuning(r);
      retune(s, tune);
      rtl.set_tuning(tune);
    }
    if (r.chance(3)) run = !run;
    if (r.chance(3)) noise = r.below(2) == 0 ? 0 : 1 + r.below(40);
    const bool clear = r.chance(4);
    FastInputs in{};
    in.run = run && r.below(1000) != 0;
    // Setpoints every ten ticks, as the slow loop posts them, with gaps long enough for
    // the stale watchdog; targets near the legs, across the stroke or beyond any format.
    if (quiet == 0 && r.chance(2)) quiet = r.range(30, 120);
    in.has_setpoint = quiet == 0 && ((k % kInterpolationTicks == 0 && !r.chance(40)) || r.chance(5));
    if (quiet > 0) --quiet;
    if (in.has_setpoint) {
      for (int i = 0; i < kChannels; ++i) {
        const int kind = r.below(100);
        if (kind < 60) {
          sp.target[i] = fx::from_double<Position>(legs[i].x_m + (r.below(2001) - 1000) * 2e-6);
        } else if (kind < 90) {
          sp.target[i] = fx::from_double<Position>(-0.02 + 0.24 * (r.next() / 4294967296.0));
        } else {
          sp.target[i] = any<Position>(r);
        }
        const int rk = r.below(100);
        sp.rate[i] = rk < 50 ? Velocity{}
                             : (rk < 95 ? fx::from_double<Velocity>((r.below(2001) - 1000) * 5e-5) : any<Velocity>(r));
        const int fk = r.below(100);
        sp.duty_ff[i] =
            fk < 40 ? Duty{} : (fk < 95 ? fx::from_double<Duty>((r.below(2001) - 1000) * 5e-4) : any<Duty>(r));
      }
      in.setpoint = sp;
    }
    for (int i = 0; i < kChannels; ++i) {
      WalkLeg& leg = legs[i];
      if (r.chance(1)) leg.jammed = !leg.jammed;
      if (!leg.jammed) leg.x_m += last.duty[i].to_double() * leg.speed_m_s * 1e-3;
      if (leg.x_m < -0.005) leg.x_m = -0.005;
      if (leg.x_m > 0.205) leg.x_m = 0.205;
      long code = std::lround(205 + leg.x_m / 0.2 * (3890 - 205)) + (noise == 0 ? 0 : r.below(2 * noise + 1) - noise);
      if (code < 0) code = 0;
      if (code > 4095) code = 4095;
      const int bad = r.below(1000);
      if (bad < 3)
        code = r.below(41);  // at or below open_low
      else if (bad < 6)
        code = 4055 + r.below(41);  // at or above open_high
      else if (bad < 8)
        code = r.range(4096, 65535);  // beyond 12 bits
      else if (bad < 9)
        code = r.below(65536);  // anything
      in.adc_code[i] = static_cast<std::uint16_t>(code);
    }
    if (clear) clear_fast_faults(s);
    FastOutputs cpp{};
    fast_step_built_in(s, in.adc_code, in, cpp);
    FastOutputs hw{};
    const int clocks = rtl.step(in.adc_code, in, clear, hw);
    if (clocks > max_clocks) max_clocks = clocks;
    compare(n, "random walk", k, cpp, hw);
    cover(n, cpp);
    last = cpp;
    ++ticks;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: pl_fastloop_tb VECTORS_FILE [RANDOM_TICKS]\n");
    return 2;
  }
  const long random_ticks = argc >= 3 ? std::atol(argv[2]) : 1000000L;
  Counts n;
  long vector_ticks = 0, walk_ticks = 0;
  int max_clocks = 0;
  const bool vectors_ok = replay_vectors(argv[1], n, vector_ticks, max_clocks);
  if (!vectors_ok) ++n.failed;
  random_walk(random_ticks, 0x5EED5EEDULL, n, walk_ticks, max_clocks);
  std::printf("golden vectors: %ld ticks, each against the file and the C++ step\n", vector_ticks);
  std::printf("random walk: %ld ticks against fast_step_built_in\n", walk_ticks);
  std::printf("values compared: %ld; latency start to done: at most %d clocks (%.2f us at 50 MHz)\n", n.values,
              max_clocks, max_clocks / 50.0);
  std::printf(
      "random walk coverage (channel-ticks, or ticks for the latched faults): driven %ld,"
      " saturated %ld, soft-limited %ld, holding %ld, invalid code %ld, unprimed %ld;"
      " open pot %ld, tracking %ld, stale setpoint %ld, any fault %ld\n",
      n.driven, n.saturated, n.soft_limited, n.holding, n.invalid, n.unprimed, n.open_pot, n.tracking, n.stale,
      n.faulted);
  const long paths[] = {n.driven,   n.saturated, n.soft_limited, n.holding, n.invalid,
                        n.unprimed, n.open_pot,  n.tracking,     n.stale};
  for (long p : paths) {
    if (random_ticks >= 10000 && p == 0) {
      std::printf("FAIL the random walk never took one of the step's paths (a zero above)\n");
      ++n.failed;
    }
  }
  std::printf("%ld passed, %ld failed\n", n.passed, n.failed);
  return n.failed == 0 && max_clocks > 0 ? 0 : 1;
}
