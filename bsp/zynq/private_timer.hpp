// The SCU private timer of CPU0 (Cortex-A9 MPCore TRM 4.1; base in hardware.md). Here a
// free-running clock for the firmware's task timing: it counts down from 0xFFFFFFFF and
// reloads, and now() returns the counts elapsed, increasing and wrapping.
// On the board it counts at CPU/2 (333 MHz). Under QEMU it counts every 10 ns of virtual
// time, and with -icount shift=0 one instruction is 1 ns: one count is 10 instructions.
#pragma once

#include <cstdint>

#include "mmio.hpp"

namespace stewart::bsp::zynq {

inline constexpr std::uintptr_t kPrivateTimerBase = 0xF8F00600U;

class PrivateTimer {
 public:
  static void start_free_running() noexcept {
    mmio32(kPrivateTimerBase + kControl) = 0;
    mmio32(kPrivateTimerBase + kLoad) = 0xFFFFFFFFU;
    mmio32(kPrivateTimerBase + kControl) = kEnable | kAutoReload;  // prescaler 0, no interrupt
  }
  static std::uint32_t now() noexcept { return 0xFFFFFFFFU - mmio32(kPrivateTimerBase + kCounter); }

 private:
  static constexpr std::uintptr_t kLoad = 0x00;
  static constexpr std::uintptr_t kCounter = 0x04;
  static constexpr std::uintptr_t kControl = 0x08;
  static constexpr std::uint32_t kEnable = 1U << 0;
  static constexpr std::uint32_t kAutoReload = 1U << 1;
};

}  // namespace stewart::bsp::zynq
