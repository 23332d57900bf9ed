// The fast loop in the fabric (bsp/zynq/pl/pl_fastloop.v, docs/pl_io.md) as the firmware's
// fast step: a runtime::FastStepper that reads the results of the step the PL ran at this
// strobe and posts what the tick decided for the next one. The PL's step is the C++ step
// bit for bit (tests/pl); what differs is when the inputs arrive: a setpoint, a run or a
// clear posted in tick k is stepped with at strobe k + 1, one millisecond later than the
// CPU's own step takes it (the interpolation that follows spans ten).
//
// The register access is a parameter (Regs: read(offset), write(offset, value), made from
// the stepper's ctx), so that tests/pl runs this very code against the Verilated block
// over AXI; on the Zynq it is the PL's memory map (PlIoMmio).
#pragma once

#include <cstdint>

#include "fastloop/fast_loop.hpp"
#include "mmio.hpp"
#include "pl_io.hpp"

namespace stewart::bsp::zynq {

// The block's registers at kPlIoBase, as the image reaches them.
struct PlIoMmio {
  explicit PlIoMmio(void* /*ctx*/) noexcept {}
  std::uint32_t read(std::uintptr_t offset) const noexcept { return mmio32(kPlIoBase + offset); }
  void write(std::uintptr_t offset, std::uint32_t value) const noexcept { mmio32(kPlIoBase + offset) = value; }
};

template <class Regs>
class PlFastLoopT {
 public:
  static constexpr std::uint32_t kFeature = 1U << 8;  // STATUS: the block has the fast loop
  static constexpr std::uintptr_t kControl = 0x100, kFlags0 = 0x10C, kFlags1 = 0x110, kTarget0 = 0x120, kRate0 = 0x140,
                                  kDutyFf0 = 0x160, kCalOffset0 = 0x180, kCalGain0 = 0x1A0, kPositionAlpha = 0x1C0,
                                  kVelocityAlpha = 0x1C4, kKp = 0x1C8, kKi = 0x1CC, kHoldEnter = 0x1D0,
                                  kHoldLeave = 0x1D4, kSoftMin = 0x1D8, kSoftMax = 0x1DC, kTrackingLimit = 0x1E0,
                                  kStallDuty = 0x1E4, kStallDutyNeg = 0x1E8, kStallTravel = 0x1EC,
                                  kTrackingTicks = 0x1F0, kOutDuty0 = 0x200, kOutPosition0 = 0x220,
                                  kOutVelocity0 = 0x240, kOutReference0 = 0x260;
  static constexpr std::uint32_t kFabric = 1U << 0, kRun = 1U << 1, kClear = 1U << 2, kPost = 1U << 3, kTune = 1U << 4;

  // The block answered its ID (PlIo) and reports the fast loop.
  static bool present(void* ctx = nullptr) noexcept { return (Regs(ctx).read(PlIo::kStatus) & kFeature) != 0U; }

  // runtime::FastStepper::step. Reads this strobe's outputs, then writes the tuning when the
  // firmware replaced it (and on the first step), the setpoint when one was posted, and the
  // control word.
  static void step(void* ctx, fastloop::FastState& s, const std::uint16_t (&/*code*/)[fastloop::kChannels],
                   const fastloop::FastInputs& in, fastloop::FastOutputs& out, bool cleared, bool retuned) noexcept {
    using namespace fastloop;
    const Regs r(ctx);
    for (int i = 0; i < kChannels; ++i) {
      const std::uintptr_t k = 4U * static_cast<std::uint32_t>(i);
      out.duty[i] = Duty::from_raw(signed_word(r.read(kOutDuty0 + k)));
      out.position[i] = Position::from_raw(signed_word(r.read(kOutPosition0 + k)));
      out.velocity[i] = Velocity::from_raw(signed_word(r.read(kOutVelocity0 + k)));
      out.reference[i] = Position::from_raw(signed_word(r.read(kOutReference0 + k)));
    }
    const std::uint32_t f0 = r.read(kFlags0);
    const std::uint32_t f1 = r.read(kFlags1);
    out.invalid_code = static_cast<std::uint8_t>(f0 & 0x3FU);
    out.open_pot = static_cast<std::uint8_t>((f0 >> 8) & 0x3FU);
    out.tracking = static_cast<std::uint8_t>((f0 >> 16) & 0x3FU);
    out.stale_setpoint = ((f0 >> 24) & 1U) != 0U;
    out.saturated = static_cast<std::uint8_t>(f1 & 0x3FU);
    out.soft_limited = static_cast<std::uint8_t>((f1 >> 8) & 0x3FU);
    out.primed = static_cast<std::uint8_t>((f1 >> 16) & 0x3FU);
    out.holding = static_cast<std::uint8_t>((f1 >> 24) & 0x3FU);

    std::uint32_t control = in.run ? (kFabric | kRun) : 0U;
    if (cleared) control |= kClear;
    if (retuned || !written_) {
      write_tuning(r, s.tune);
      written_ = true;
      control |= kTune;
    }
    if (in.has_setpoint) {
      for (int i = 0; i < kChannels; ++i) {
        const std::uintptr_t k = 4U * static_cast<std::uint32_t>(i);
        r.write(kTarget0 + k, word(in.setpoint.target[i].raw()));
        r.write(kRate0 + k, word(in.setpoint.rate[i].raw()));
        r.write(kDutyFf0 + k, word(in.setpoint.duty_ff[i].raw()));
      }
      control |= kPost;
    }
    r.write(kControl, control);
  }

  // The CPU's duties drive the PWM again (the drives go off first, PlIo::drives_off).
  static void hand_back(void* ctx = nullptr) noexcept { Regs(ctx).write(kControl, 0U); }

  // The next step writes the whole tuning again (after the block was reset).
  static void forget_tuning() noexcept { written_ = false; }

 private:
  static void write_tuning(const Regs& r, const fastloop::Tuning& t) noexcept {
    for (int i = 0; i < fastloop::kChannels; ++i) {
      const std::uintptr_t k = 4U * static_cast<std::uint32_t>(i);
      r.write(kCalOffset0 + k, word(t.cal.offset[i].raw()));
      r.write(kCalGain0 + k, word(t.cal.gain[i].raw()));
    }
    r.write(kPositionAlpha, word(t.position_alpha.raw()));
    r.write(kVelocityAlpha, word(t.velocity_alpha.raw()));
    r.write(kKp, word(t.kp.raw()));
    r.write(kKi, word(t.ki.raw()));
    r.write(kHoldEnter, word(t.hold_enter.raw()));
    r.write(kHoldLeave, word(t.hold_leave.raw()));
    r.write(kSoftMin, word(t.soft_min.raw()));
    r.write(kSoftMax, word(t.soft_max.raw()));
    r.write(kTrackingLimit, word(t.tracking_limit.raw()));
    r.write(kStallDuty, word(t.stall_duty.raw()));
    r.write(kStallDutyNeg, word(t.stall_duty_neg.raw()));
    r.write(kStallTravel, word(t.stall_travel.raw()));
    r.write(kTrackingTicks, t.tracking_ticks);
  }
  // A raw value as the register's two's complement bits (the PL keeps the format's width).
  static std::uint32_t word(std::int64_t raw) noexcept { return static_cast<std::uint32_t>(raw); }
  // The PL sign-extends every signed output to 32 bits.
  static std::int32_t signed_word(std::uint32_t w) noexcept {
    return w <= 0x7FFFFFFFU ? static_cast<std::int32_t>(w) : -static_cast<std::int32_t>(~w) - 1;
  }

  static inline bool written_ = false;  // the PL's tuning registers hold the firmware's
};

using PlFastLoop = PlFastLoopT<PlIoMmio>;

}  // namespace stewart::bsp::zynq
