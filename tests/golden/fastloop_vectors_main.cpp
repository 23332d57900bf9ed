// Golden vectors of the fast loop: input sequences and the raw outputs fast_step gives them.
//   fastloop_vectors --write            prints the vectors (make golden stores them in
//                                       tests/golden/fastloop_vectors.txt)
//   fastloop_vectors --check FILE       replays FILE's inputs and exits 1 at the first
//                                       output that differs from FILE's, bit for bit
//
// The inputs come from scenarios closed around a crude leg (an integrator of the duty with
// ADC quantisation and, in one scenario, noise): steps, ramps, saturation, soft limits,
// faults and their clearing. Only the inputs and fast_step's outputs are stored, so the
// leg model here can change without touching what the check compares.
//
// One line per tick:
//   <scenario> <tick> <run> <clear> <adc0..5> <has_setpoint> [<target0..5> <rate0..5> <ff0..5>]
//   | <duty0..5> <position0..5> <velocity0..5> <reference0..5>
//     <invalid> <open_pot> <tracking> <stale> <saturated> <soft_limited> <primed> <holding>
// every fixed-point value as its raw integer.
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "fastloop/fast_loop.hpp"

namespace {

using namespace stewart::fastloop;

struct Tick {
  bool run = false;
  bool clear = false;
  FastInputs in{};
};

void print_tick(std::FILE* f, int scenario, int tick, const Tick& t, const FastOutputs& o) {
  std::fprintf(f, "%d %d %d %d", scenario, tick, t.run ? 1 : 0, t.clear ? 1 : 0);
  for (int i = 0; i < kChannels; ++i) std::fprintf(f, " %u", static_cast<unsigned>(t.in.adc_code[i]));
  std::fprintf(f, " %d", t.in.has_setpoint ? 1 : 0);
  if (t.in.has_setpoint) {
    for (int i = 0; i < kChannels; ++i) std::fprintf(f, " %" PRId64, t.in.setpoint.target[i].raw());
    for (int i = 0; i < kChannels; ++i) std::fprintf(f, " %" PRId64, t.in.setpoint.rate[i].raw());
    for (int i = 0; i < kChannels; ++i) std::fprintf(f, " %" PRId64, t.in.setpoint.duty_ff[i].raw());
  }
  std::fprintf(f, " |");
  for (int i = 0; i < kChannels; ++i) std::fprintf(f, " %" PRId64, o.duty[i].raw());
  for (int i = 0; i < kChannels; ++i) std::fprintf(f, " %" PRId64, o.position[i].raw());
  for (int i = 0; i < kChannels; ++i) std::fprintf(f, " %" PRId64, o.velocity[i].raw());
  for (int i = 0; i < kChannels; ++i) std::fprintf(f, " %" PRId64, o.reference[i].raw());
  std::fprintf(f, " %u %u %u %u %u %u %u %u\n", static_cast<unsigned>(o.invalid_code),
               static_cast<unsigned>(o.open_pot), static_cast<unsigned>(o.tracking),
               o.stale_setpoint ? 1U : 0U, static_cast<unsigned>(o.saturated),
               static_cast<unsigned>(o.soft_limited), static_cast<unsigned>(o.primed),
               static_cast<unsigned>(o.holding));
}

FastOutputs run_tick(FastState& s, const Tick& t) {
  if (t.clear) clear_fast_faults(s);
  FastInputs in = t.in;
  in.run = t.run;
  return fast_step(kFastConfig, s, in);
}

// ---- the generator's leg and scenarios -------------------------------------------------

constexpr double kStroke = stewart::params::kFastLoop.stroke_m;
constexpr double kFullDutySpeed_m_s = 0.036;   // 46 mm/s less the L298N drop
constexpr double kTick_s = 1e-3;

std::uint32_t xorshift(std::uint32_t& s) {
  s ^= s << 13;
  s ^= s >> 17;
  s ^= s << 5;
  return s;
}

struct Leg {
  double x_m;
  bool stalled = false;
  void apply(double duty) {
    if (!stalled) x_m += duty * kFullDutySpeed_m_s * kTick_s;
    if (x_m < 0.0) x_m = 0.0;
    if (x_m > kStroke) x_m = kStroke;
  }
  std::uint16_t code(int channel, int noise) const {
    const int retracted = stewart::params::kFastLoop.adc_code_retracted[channel];
    const int extended = stewart::params::kFastLoop.adc_code_extended[channel];
    const double c = retracted + x_m / kStroke * (extended - retracted);
    long v = static_cast<long>(c + 0.5) + noise;
    if (v < 0) v = 0;
    if (v > 4095) v = 4095;
    return static_cast<std::uint16_t>(v);
  }
};

struct Scenario {
  const char* name;
  int ticks;
};

constexpr Scenario kScenarios[] = {
    {"step", 250}, {"ramp", 200}, {"saturation", 450}, {"soft_limits", 200},
    {"faults", 720}, {"noise", 300},
};

Setpoint hold_setpoint(const double target_m[kChannels], double rate_m_s, double duty_ff) {
  Setpoint sp{};
  for (int i = 0; i < kChannels; ++i) {
    sp.target[i] = fx::from_double<Position>(target_m[i]);
    sp.rate[i] = fx::from_double<Velocity>(rate_m_s);
    sp.duty_ff[i] = fx::from_double<Duty>(duty_ff);
  }
  return sp;
}

// The inputs of tick k of scenario `sc`, given the legs (closed loop in the generator).
Tick make_tick(int sc, int k, Leg legs[kChannels], std::uint32_t& rng) {
  Tick t;
  t.run = k >= 20;  // every scenario starts idle: the loop primes and follows the legs
  const bool post = t.run && k % kInterpolationTicks == 0;
  double target[kChannels];
  for (int i = 0; i < kChannels; ++i) target[i] = 0.1 + 0.004 * i;
  double rate = 0.0;
  double ff = 0.0;
  int noise_amplitude = 0;
  switch (sc) {
    case 0:  // step of 5 to 15 mm at tick 100
      for (int i = 0; i < kChannels; ++i) target[i] += k >= 100 ? 0.005 + 0.002 * i : 0.0;
      break;
    case 1:  // ramp at 20 mm/s with the matching feed-forward
      rate = k >= 50 ? 0.02 : 0.0;
      ff = rate / kFullDutySpeed_m_s;
      for (int i = 0; i < kChannels; ++i) target[i] += k >= 50 ? rate * (k - 50) * kTick_s : 0.0;
      break;
    case 2:  // 60 mm away: duty limit and slew, then back (anti-windup recovery)
      for (int i = 0; i < kChannels; ++i) target[i] += (k >= 50 && k < 300) ? 0.06 : 0.0;
      break;
    case 3:  // targets beyond both ends: soft limits hold the legs inside
      for (int i = 0; i < kChannels; ++i) {
        target[i] = (i % 2 == 0) ? kStroke + 0.01 : -0.01;
      }
      break;
    case 4:  // faults: a 2-tick glitch, two open pots, clears, a stalled leg, a stale setpoint
      if (k == 200 || k == 300) t.clear = true;
      if (k >= 320) target[4] += 0.03;
      if (k == 320) legs[4].stalled = true;
      if (k == 560) {
        t.clear = true;
        legs[4].stalled = false;
      }
      break;
    default:  // noise of +-3 codes on a sine
      noise_amplitude = 3;
      for (int i = 0; i < kChannels; ++i) target[i] += 0.01 * std::sin(0.02 * k + i);
      break;
  }
  for (int i = 0; i < kChannels; ++i) {
    const int noise = noise_amplitude == 0
                          ? 0
                          : static_cast<int>(xorshift(rng) % (2U * noise_amplitude + 1U)) - noise_amplitude;
    t.in.adc_code[i] = legs[i].code(i, noise);
  }
  if (sc == 4 && k >= 100 && k < 102) t.in.adc_code[0] = 0;     // glitch: no fault
  if (sc == 4 && k >= 250 && k < 256) t.in.adc_code[2] = 4095;  // open pot at k = 252
  if (sc == 4 && k >= 150 && k < 154) t.in.adc_code[1] = 5000;  // beyond 12 bits: k = 152
  // Scenario 4 stops posting at tick 600: the stale-setpoint watchdog must fire.
  const bool posting = post && !(sc == 4 && k >= 600);
  if (posting) {
    t.in.has_setpoint = true;
    t.in.setpoint = hold_setpoint(target, rate, ff);
  }
  return t;
}

int write_vectors() {
  std::printf("# fast-loop golden vectors, written by `fastloop_vectors --write` (make golden)\n");
  for (int sc = 0; sc < static_cast<int>(sizeof kScenarios / sizeof kScenarios[0]); ++sc) {
    std::printf("# scenario %d %s\n", sc, kScenarios[sc].name);
    FastState s = initial_fast_state();
    Leg legs[kChannels];
    for (int i = 0; i < kChannels; ++i) legs[i].x_m = 0.1 + 0.003 * i;
    if (sc == 3) {
      for (int i = 0; i < kChannels; ++i) legs[i].x_m = (i % 2 == 0) ? kStroke - 0.004 : 0.004;
    }
    std::uint32_t rng = 0x9E3779B9U + static_cast<std::uint32_t>(sc);
    for (int k = 0; k < kScenarios[sc].ticks; ++k) {
      const Tick t = make_tick(sc, k, legs, rng);
      const FastOutputs o = run_tick(s, t);
      print_tick(stdout, sc, k, t, o);
      for (int i = 0; i < kChannels; ++i) legs[i].apply(o.duty[i].to_double());
    }
  }
  return 0;
}

// ---- replay ----------------------------------------------------------------------------

bool read_int(char*& p, long long& v) {
  char* end = nullptr;
  v = std::strtoll(p, &end, 10);
  if (end == p) return false;
  p = end;
  return true;
}

int check_vectors(const char* path) {
  std::FILE* f = std::fopen(path, "r");
  if (f == nullptr) {
    std::fprintf(stderr, "fastloop_vectors: cannot open %s\n", path);
    return 2;
  }
  static char line[4096];
  FastState s = initial_fast_state();
  int scenario = -1;
  long ticks = 0;
  long line_no = 0;
  while (std::fgets(line, sizeof line, f) != nullptr) {
    ++line_no;
    if (line[0] == '#' || line[0] == '\n') continue;
    char* p = line;
    long long sc = 0, tick = 0, run = 0, clear = 0, v = 0;
    Tick t;
    bool ok = read_int(p, sc) && read_int(p, tick) && read_int(p, run) && read_int(p, clear);
    for (int i = 0; ok && i < kChannels; ++i) {
      ok = read_int(p, v) && v >= 0 && v <= 0xFFFF;
      t.in.adc_code[i] = static_cast<std::uint16_t>(v);
    }
    long long has = 0;
    ok = ok && read_int(p, has);
    if (ok && has != 0) {
      t.in.has_setpoint = true;
      for (int i = 0; ok && i < kChannels; ++i) {
        ok = read_int(p, v);
        t.in.setpoint.target[i] = Position::from_raw(v);
      }
      for (int i = 0; ok && i < kChannels; ++i) {
        ok = read_int(p, v);
        t.in.setpoint.rate[i] = Velocity::from_raw(v);
      }
      for (int i = 0; ok && i < kChannels; ++i) {
        ok = read_int(p, v);
        t.in.setpoint.duty_ff[i] = Duty::from_raw(v);
      }
    }
    while (ok && *p == ' ') ++p;
    ok = ok && *p == '|';
    if (!ok) {
      std::fprintf(stderr, "fastloop_vectors: %s:%ld: malformed input\n", path, line_no);
      std::fclose(f);
      return 2;
    }
    ++p;
    t.run = run != 0;
    t.clear = clear != 0;
    if (sc != scenario) {
      scenario = static_cast<int>(sc);
      s = initial_fast_state();
    }
    const FastOutputs o = run_tick(s, t);
    // Print what we got in the file's format and compare the output part as text: the
    // numbers are integers, so equal text is equal bits.
    static char mine[4096];
    std::FILE* m = fmemopen(mine, sizeof mine, "w");
    print_tick(m, scenario, static_cast<int>(tick), t, o);
    std::fclose(m);
    const char* bar = std::strchr(mine, '|');
    if (bar == nullptr || std::strcmp(bar + 1, p) != 0) {
      std::fprintf(stderr, "fastloop_vectors: %s:%ld: scenario %lld tick %lld differs\n  want:%s  got: %s",
                   path, line_no, sc, tick, p, bar != nullptr ? bar + 1 : "?\n");
      std::fclose(f);
      return 1;
    }
    ++ticks;
  }
  std::fclose(f);
  if (ticks == 0) {
    std::fprintf(stderr, "fastloop_vectors: %s has no vectors (run `make golden`)\n", path);
    return 1;
  }
  std::printf("fastloop_vectors: %ld ticks over %d scenarios match %s bit for bit\n", ticks,
              scenario + 1, path);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "--write") == 0) return write_vectors();
  if (argc == 3 && std::strcmp(argv[1], "--check") == 0) return check_vectors(argv[2]);
  std::fprintf(stderr, "usage: fastloop_vectors --write | --check FILE\n");
  return 2;
}
