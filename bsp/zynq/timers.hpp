// The Cortex-A9 MPCore timers of CPU0 (Cortex-A9 MPCore TRM 4.1-4.3; bases in docs/hardware.md),
// both clocked at CPU/2 (333 MHz) on the board.
//   PrivateTimer  counts down and reloads: the 1 kHz tick interrupt (ID 29), or a
//                 free-running clock in the PIL image.
//   GlobalTimer   64-bit, counts up: the board image's task-timing clock.
// Under QEMU both count every 10 ns of virtual time; with -icount shift=0 one instruction is
// 1 ns, so one count is 10 instructions.
#pragma once

#include <cstdint>

#include "mmio.hpp"

namespace stewart::bsp::zynq {

inline constexpr std::uintptr_t kPrivateTimerBase = 0xF8F00600U;
inline constexpr std::uintptr_t kGlobalTimerBase = 0xF8F00200U;

class PrivateTimer {
 public:
  static void start_free_running() noexcept {
    reg(kControl) = 0;
    reg(kLoad) = 0xFFFFFFFFU;
    reg(kControl) = kEnable | kAutoReload;  // prescaler 0, no interrupt
  }
  static std::uint32_t now() noexcept { return 0xFFFFFFFFU - reg(kCounter); }

  // An interrupt every `counts` timer counts.
  static void start_periodic(std::uint32_t counts) noexcept {
    reg(kControl) = 0;
    reg(kInterruptStatus) = 1U;
    reg(kLoad) = counts - 1U;
    reg(kControl) = kEnable | kAutoReload | kIrqEnable;
  }
  static void acknowledge() noexcept { reg(kInterruptStatus) = 1U; }

 private:
  static constexpr std::uintptr_t kLoad = 0x00, kCounter = 0x04, kControl = 0x08, kInterruptStatus = 0x0C;
  static constexpr std::uint32_t kEnable = 1U << 0, kAutoReload = 1U << 1, kIrqEnable = 1U << 2;
  static volatile std::uint32_t& reg(std::uintptr_t offset) noexcept { return mmio32(kPrivateTimerBase + offset); }
};

class GlobalTimer {
 public:
  static void start() noexcept { mmio32(kGlobalTimerBase + kControl) = kEnable; }
  // The low word: task timing only takes differences, and wraps after 12.9 s.
  static std::uint32_t now() noexcept { return mmio32(kGlobalTimerBase + kCounterLow); }

 private:
  static constexpr std::uintptr_t kCounterLow = 0x00, kControl = 0x08;
  static constexpr std::uint32_t kEnable = 1U << 0;
};

}  // namespace stewart::bsp::zynq
