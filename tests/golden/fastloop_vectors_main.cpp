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
// The file's format is fastloop_vector_file.hpp's, which every bench that replays it reads.
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "fastloop/fast_loop.hpp"
#include "fastloop_vector_file.hpp"

namespace {

using namespace stewart::fastloop;

struct Tick {
  bool run = false;
  bool clear = false;
  FastInputs in{};
};

void print_tick(std::FILE* f, int scenario, int tick, const Tick& t, const FastOutputs& o) {
  stewart::golden::FastVector v;
  v.scenario = scenario;
  v.tick = tick;
  v.run = t.run;
  v.clear = t.clear;
  v.in = t.in;
  v.out = o;
  stewart::golden::write_fast_vector(f, v);
}

FastOutputs run_tick(FastState& s, const Tick& t) {
  if (t.clear) clear_fast_faults(s);
  FastInputs in = t.in;
  in.run = t.run;
  return fast_step(kFastConfig, s, in);
}

// ---- the generator's leg and scenarios -------------------------------------------------

constexpr double kStroke = stewart::params::kFastLoop.stroke_m;
constexpr double kFullDutySpeed_m_s = 0.036;  // 46 mm/s less the L298N drop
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
    {"step", 250}, {"ramp", 200}, {"saturation", 450}, {"soft_limits", 200}, {"faults", 720}, {"noise", 300},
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
    const int noise =
        noise_amplitude == 0 ? 0 : static_cast<int>(xorshift(rng) % (2U * noise_amplitude + 1U)) - noise_amplitude;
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

int check_vectors(const char* path) {
  stewart::golden::FastVectorReader reader(path);
  if (!reader.opened()) {
    std::fprintf(stderr, "fastloop_vectors: %s\n", reader.what());
    return 2;
  }
  FastState s = initial_fast_state();
  int scenario = -1;
  long ticks = 0;
  stewart::golden::FastVector v;
  for (;;) {
    const auto next = reader.next(v);
    if (next == stewart::golden::FastVectorReader::Next::kEnd) break;
    if (next == stewart::golden::FastVectorReader::Next::kMalformed) {
      std::fprintf(stderr, "fastloop_vectors: %s\n", reader.what());
      return 2;
    }
    if (v.scenario != scenario) {
      scenario = v.scenario;
      s = initial_fast_state();
    }
    Tick t;
    t.run = v.run;
    t.clear = v.clear;
    t.in = v.in;
    const FastOutputs o = run_tick(s, t);
    if (!stewart::golden::same_outputs(o, v.out)) {
      std::fprintf(stderr, "fastloop_vectors: %s: scenario %d tick %ld differs\n  want: ", path, v.scenario, v.tick);
      stewart::golden::write_fast_vector(stderr, v);
      v.out = o;
      std::fprintf(stderr, "  got:  ");
      stewart::golden::write_fast_vector(stderr, v);
      return 1;
    }
    ++ticks;
  }
  if (ticks == 0) {
    std::fprintf(stderr, "fastloop_vectors: %s has no vectors (run `make golden`)\n", path);
    return 1;
  }
  std::printf("fastloop_vectors: %ld ticks over %d scenarios match %s bit for bit\n", ticks, scenario + 1, path);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "--write") == 0) return write_vectors();
  if (argc == 3 && std::strcmp(argv[1], "--check") == 0) return check_vectors(argv[2]);
  std::fprintf(stderr, "usage: fastloop_vectors --write | --check FILE\n");
  return 2;
}
