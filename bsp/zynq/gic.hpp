// The Cortex-A9 MPCore GIC (PL390): distributor and CPU0's interface (bases in docs/hardware.md;
// register map from the GIC architecture specification v1). Every source used here has the
// same priority, so nothing nests: the tick and the UARTs take turns.
#pragma once

#include <cstdint>

#include "mmio.hpp"

namespace stewart::bsp::zynq {

inline constexpr std::uintptr_t kGicDist = 0xF8F01000U;
inline constexpr std::uintptr_t kGicCpu = 0xF8F00100U;
inline constexpr std::uint32_t kIrqPrivateTimer = 29;  // docs/hardware.md
inline constexpr std::uint32_t kIrqUart0 = 59;         // UG585 table 7-4
inline constexpr std::uint32_t kIrqUart1 = 82;
inline constexpr std::uint32_t kIrqPlTick = 61;  // IRQ_F2P[0], UG585 table 7-4
inline constexpr std::uint32_t kIrqSpurious = 1023;

class Gic {
 public:
  static void init() noexcept {
    mmio32(kGicDist + kDistCtrl) = 0;
    mmio32(kGicCpu + kCpuPriorityMask) = 0xF0U;  // let every priority below 0xF0 through
    mmio32(kGicCpu + kCpuCtrl) = 1;
    mmio32(kGicDist + kDistCtrl) = 1;
  }
  static void enable(std::uint32_t id) noexcept {
    // Byte-wide fields, written as the words that hold them.
    const std::uintptr_t word = (id / 4U) * 4U;
    const std::uint32_t shift = (id % 4U) * 8U;
    set_byte(kGicDist + kDistPriority + word, shift, kPriority);
    if (id >= 32U) set_byte(kGicDist + kDistTargets + word, shift, 0x01U);  // to CPU0
    mmio32(kGicDist + kDistSetEnable + (id / 32U) * 4U) = 1U << (id % 32U);
  }
  // A shared peripheral interrupt as active-high level (ICDICFR field 0b01), as the PL's
  // tick is: it stays high until its source is acknowledged.
  static void level_high(std::uint32_t id) noexcept {
    const std::uintptr_t reg = kGicDist + kDistConfig + (id / 16U) * 4U;
    const std::uint32_t shift = (id % 16U) * 2U;
    mmio32(reg) = (mmio32(reg) & ~(3U << shift)) | (1U << shift);
  }
  static std::uint32_t acknowledge() noexcept { return mmio32(kGicCpu + kCpuAck); }
  static void end(std::uint32_t iar) noexcept { mmio32(kGicCpu + kCpuEoi) = iar; }

 private:
  static void set_byte(std::uintptr_t reg, std::uint32_t shift, std::uint32_t v) noexcept {
    const std::uint32_t old = mmio32(reg);
    mmio32(reg) = (old & ~(0xFFU << shift)) | (v << shift);
  }
  static constexpr std::uintptr_t kDistCtrl = 0x000;
  static constexpr std::uintptr_t kDistSetEnable = 0x100;
  static constexpr std::uintptr_t kDistPriority = 0x400;
  static constexpr std::uintptr_t kDistTargets = 0x800;
  static constexpr std::uintptr_t kDistConfig = 0xC00;
  static constexpr std::uintptr_t kCpuCtrl = 0x00;
  static constexpr std::uintptr_t kCpuPriorityMask = 0x04;
  static constexpr std::uintptr_t kCpuAck = 0x0C;
  static constexpr std::uintptr_t kCpuEoi = 0x10;
  static constexpr std::uint32_t kPriority = 0xA0U;
};

}  // namespace stewart::bsp::zynq
