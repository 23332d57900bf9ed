#include "rtl/pl_fastloop_model.hpp"

#include <cstdio>
#include <cstdlib>

#include "Vpl_fastloop.h"
#include "verilated.h"

namespace stewart::sim {

namespace {

using namespace fastloop;

// A Verilator wide port is 32-bit words; fields are packed from bit 0 up, channel 0 first.
template <std::size_t N>
std::uint64_t get_bits(const VlWide<N>& w, int lo, int width) {
  std::uint64_t v = 0;
  for (int b = 0; b < width; ++b) {
    const int k = lo + b;
    if ((w[k / 32] >> (k % 32)) & 1U) v |= std::uint64_t{1} << b;
  }
  return v;
}

template <std::size_t N>
void set_bits(VlWide<N>& w, int lo, int width, std::uint64_t v) {
  for (int b = 0; b < width; ++b) {
    const int k = lo + b;
    const std::uint32_t m = 1U << (k % 32);
    if ((v >> b) & 1U) {
      w[k / 32] |= m;
    } else {
      w[k / 32] &= ~m;
    }
  }
}

// The low `width` bits of v as a two's complement number.
std::int64_t signed_field(std::uint64_t v, int width) {
  const std::uint64_t mask = (std::uint64_t{1} << width) - 1U;
  std::uint64_t m = v & mask;
  if (((m >> (width - 1)) & 1U) != 0) m |= ~mask;
  return static_cast<std::int64_t>(m);
}

std::uint32_t raw28(std::int64_t r) { return static_cast<std::uint32_t>(r) & 0x0FFFFFFFU; }

// The clocks a step may take before the block counts as hung: a step is ~125.
constexpr int kStepClockLimit = 10000;

}  // namespace

PlFastLoop::PlFastLoop(std::uint32_t random_init_seed) {
  if (random_init_seed != 0U) {
    Verilated::randReset(2);
    Verilated::randSeed(static_cast<int>(random_init_seed & 0x7FFFFFFFU));
  }
  m_ = std::make_unique<Vpl_fastloop>();
  reset();
  set_tuning(tuning_of(kFastConfig));
}

PlFastLoop::~PlFastLoop() { m_->final(); }

void PlFastLoop::clock() {
  m_->clk = 0;
  m_->eval();
  m_->clk = 1;
  m_->eval();
}

void PlFastLoop::reset() {
  m_->rst_n = 0;
  m_->start = 0;
  clock();
  clock();
  m_->rst_n = 1;
  clock();
}

void PlFastLoop::set_tuning(const Tuning& t) {
  for (int i = 0; i < kChannels; ++i) {
    set_bits(m_->cal_offset, 12 * i, 12, static_cast<std::uint64_t>(t.cal.offset[i].raw()));
    set_bits(m_->cal_gain, 18 * i, 18, static_cast<std::uint64_t>(t.cal.gain[i].raw()));
  }
  m_->position_alpha = static_cast<std::uint16_t>(t.position_alpha.raw());
  m_->velocity_alpha = static_cast<std::uint16_t>(t.velocity_alpha.raw());
  m_->kp = static_cast<std::uint16_t>(t.kp.raw());
  m_->ki = static_cast<std::uint16_t>(t.ki.raw());
  m_->hold_enter = raw28(t.hold_enter.raw());
  m_->hold_leave = raw28(t.hold_leave.raw());
  m_->soft_min = raw28(t.soft_min.raw());
  m_->soft_max = raw28(t.soft_max.raw());
  m_->tracking_limit = raw28(t.tracking_limit.raw());
  m_->stall_duty = static_cast<std::uint16_t>(t.stall_duty.raw());
  m_->stall_duty_neg = static_cast<std::uint16_t>(t.stall_duty_neg.raw());
  m_->stall_travel = raw28(t.stall_travel.raw());
  m_->tracking_ticks = t.tracking_ticks;
}

int PlFastLoop::step(const std::uint16_t (&code)[kChannels], const FastInputs& in, bool clear, FastOutputs& out) {
  for (int i = 0; i < kChannels; ++i) {
    set_bits(m_->adc_code, 16 * i, 16, code[i]);
    if (in.has_setpoint) {
      set_bits(m_->sp_target, 28 * i, 28, static_cast<std::uint64_t>(in.setpoint.target[i].raw()));
      set_bits(m_->sp_rate, 28 * i, 28, static_cast<std::uint64_t>(in.setpoint.rate[i].raw()));
      set_bits(m_->sp_duty_ff, 16 * i, 16, static_cast<std::uint64_t>(in.setpoint.duty_ff[i].raw()));
    }
  }
  m_->run = in.run;
  m_->has_setpoint = in.has_setpoint;
  m_->clear = clear;
  m_->start = 1;
  clock();
  m_->start = 0;
  int clocks = 1;
  while (!m_->done && clocks < kStepClockLimit) {
    clock();
    ++clocks;
  }
  for (int i = 0; i < kChannels; ++i) {
    out.duty[i] = Duty::from_raw(signed_field(get_bits(m_->duty, 16 * i, 16), 16));
    out.position[i] = Position::from_raw(signed_field(get_bits(m_->position, 28 * i, 28), 28));
    out.velocity[i] = Velocity::from_raw(signed_field(get_bits(m_->velocity, 28 * i, 28), 28));
    out.reference[i] = Position::from_raw(signed_field(get_bits(m_->reference_out, 28 * i, 28), 28));
  }
  out.invalid_code = m_->invalid_code;
  out.open_pot = m_->open_pot;
  out.tracking = m_->tracking;
  out.stale_setpoint = m_->stale_setpoint;
  out.saturated = m_->saturated;
  out.soft_limited = m_->soft_limited;
  out.primed = m_->primed_out;
  out.holding = m_->holding_out;
  ++steps_;
  return m_->done ? clocks : -1;
}

void PlFastLoop::step_for_firmware(void* ctx, FastState& s, const std::uint16_t (&code)[kChannels],
                                   const FastInputs& in, FastOutputs& out, bool cleared, bool retuned) noexcept {
  auto* self = static_cast<PlFastLoop*>(ctx);
  // The tuning is the firmware's, replaced whole between ticks as the C++ step has it; the
  // first step takes the one the firmware started with.
  if (retuned || self->steps_ == 0) self->set_tuning(s.tune);
  if (self->step(code, in, cleared, out) < 0) {
    // A step that never ends is a broken RTL, not a condition the firmware could handle:
    // stop the run loudly rather than fly on made-up outputs.
    std::fprintf(stderr, "pl_fastloop: the RTL step did not finish in %d clocks (step %ld)\n", kStepClockLimit,
                 self->steps_);
    std::abort();
  }
}

}  // namespace stewart::sim
