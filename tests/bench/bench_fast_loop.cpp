// Cost of the 1 kHz side on this machine: one six-channel fast step (tracking, with a new
// setpoint every tenth tick), the whole Firmware::on_tick around it, and per byte the
// HFI-A9 and WitMotion decoders and the link framing.
//   build/host/bin/bench_fast_loop --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <vector>

#include "fastloop/fast_loop.hpp"
#include "params/profile.hpp"
#include "protocol/hfi_a9.hpp"
#include "runtime/firmware.hpp"
#include "protocol/link_frame.hpp"
#include "protocol/witmotion.hpp"

namespace {

using namespace stewart::protocol;

// One second of the HFI-A9 at ~150 Hz: a long and a short frame per sample.
std::vector<std::uint8_t> hfi_stream() {
  std::vector<std::uint8_t> s;
  std::uint8_t buf[kHfiLongFrame];
  for (std::uint32_t k = 0; k < 150; ++k) {
    HfiFrame g{HfiFrame::Type::gyro_accel_mag, k, {0.1F, 0.2F, 0.3F, 0.0F, 0.0F, 1.0F, 0.5F, 0.5F, 0.5F}};
    HfiFrame e{HfiFrame::Type::euler, k, {1.0F, 2.0F, 3.0F, 0, 0, 0, 0, 0, 0}};
    std::size_t n = encode_hfi_frame(g, buf, sizeof buf);
    s.insert(s.end(), buf, buf + n);
    n = encode_hfi_frame(e, buf, sizeof buf);
    s.insert(s.end(), buf, buf + n);
  }
  return s;
}

void BM_HfiA9DecodePerByte(benchmark::State& state) {
  const auto s = hfi_stream();
  HfiA9Decoder d;
  std::size_t frames = 0;
  for (auto _ : state) d.feed(s.data(), s.size(), [&frames](const HfiFrame&) { ++frames; });
  benchmark::DoNotOptimize(frames);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(s.size()));
}
BENCHMARK(BM_HfiA9DecodePerByte);

void BM_WitMotionDecodePerByte(benchmark::State& state) {
  std::vector<std::uint8_t> s;
  std::uint8_t buf[kWitPacket];
  const std::int16_t raw[4] = {100, -200, 300, 2500};
  for (int k = 0; k < 300; ++k) {
    encode_wit_packet(static_cast<std::uint8_t>(0x51 + k % 3), raw, buf, sizeof buf);
    s.insert(s.end(), buf, buf + kWitPacket);
  }
  WitMotionDecoder d;
  std::size_t packets = 0;
  for (auto _ : state) d.feed(s.data(), s.size(), [&packets](const WitPacket&) { ++packets; });
  benchmark::DoNotOptimize(packets);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(s.size()));
}
BENCHMARK(BM_WitMotionDecodePerByte);

void BM_LinkDecodePerByte(benchmark::State& state) {
  std::vector<std::uint8_t> payload(200);
  for (std::size_t i = 0; i < payload.size(); ++i) payload[i] = static_cast<std::uint8_t>(i * 7);
  std::vector<std::uint8_t> s;
  std::uint8_t frame[kLinkMaxFrame];
  for (int k = 0; k < 20; ++k) {
    const std::size_t n = encode_link_frame(payload.data(), payload.size(), frame, sizeof frame);
    s.insert(s.end(), frame, frame + n);
  }
  LinkDecoder d;
  std::size_t frames = 0;
  for (auto _ : state) d.feed(s.data(), s.size(), [&frames](const std::uint8_t*, std::size_t) { ++frames; });
  benchmark::DoNotOptimize(frames);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(s.size()));
}
BENCHMARK(BM_LinkDecodePerByte);

}  // namespace

// A fast step in closed loop around an integrating leg, so every stage does real work
// (nothing saturated, the interpolation always running).
void BM_FastStepSixChannels(benchmark::State& state) {
  using namespace stewart::fastloop;
  FastState s = initial_fast_state();
  FastInputs in{};
  double x[kChannels];
  for (int i = 0; i < kChannels; ++i) x[i] = 0.1;
  std::uint32_t k = 0;
  for (auto _ : state) {
    for (int i = 0; i < kChannels; ++i) {
      in.adc_code[i] = static_cast<std::uint16_t>(205.0 + x[i] / 0.2 * 3685.0);
    }
    in.run = k > 1;
    in.has_setpoint = k % kInterpolationTicks == 0;
    for (int i = 0; i < kChannels; ++i) {
      in.setpoint.target[i] = Position::from_raw(214748364 + static_cast<std::int64_t>((k / 500U) % 2U) * 10737418);
    }
    const FastOutputs o = fast_step(kFastConfig, s, in);
    for (int i = 0; i < kChannels; ++i) x[i] += o.duty[i].to_double() * 0.036e-3;
    benchmark::DoNotOptimize(o);
    ++k;
  }
}
BENCHMARK(BM_FastStepSixChannels);

std::uint32_t bench_clock(void*) { return 0; }

// The tick as the shell calls it: mailbox, watchdogs, fast step, publication. The slow
// step is not run, so the supervisor stays in BOOT and the fast loop idles: this is the
// bookkeeping around fast_step.
void BM_FirmwareOnTick(benchmark::State& state) {
  static stewart::runtime::Firmware fw(stewart::params::kDefault, stewart::runtime::Clock{bench_clock, nullptr, 1});
  stewart::runtime::TickInputs in{};
  for (auto& c : in.adc_code) c = 2048;
  for (auto _ : state) {
    const stewart::runtime::TickOutputs o = fw.on_tick(in);
    benchmark::DoNotOptimize(o);
  }
}
BENCHMARK(BM_FirmwareOnTick);

BENCHMARK_MAIN();
